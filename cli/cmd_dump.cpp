// `proprio dump`: prints frames from the ring in order (CSV or JSON lines).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "command.hpp"
#include "shm_client.hpp"

namespace {

void print_csv_header(const proprio_shm_topology& topo) {
  std::printf("frame,sample_time_ns,publish_time_ns,posture,confidence,flags");
  for (std::uint32_t i = 0; i < PROPRIO_SHM_JOINT_COUNT; ++i) {
    const char* n = topo.bones[i].name;
    std::printf(",%s_x,%s_y,%s_z,%s_qx,%s_qy,%s_qz,%s_qw", n, n, n, n, n, n, n);
  }
  std::printf("\n");
}

void print_csv(const proprio_shm_frame& f) {
  std::printf("%llu,%lld,%lld,%s,%.3f,%u", static_cast<unsigned long long>(f.frame_number),
              static_cast<long long>(f.sample_time_ns), static_cast<long long>(f.publish_time_ns),
              proprio::cli::posture_name(f.posture_state), static_cast<double>(f.posture_confidence),
              f.frame_flags);
  for (const proprio_shm_pose& j : f.joints) {
    std::printf(",%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f", static_cast<double>(j.position_m[0]),
                static_cast<double>(j.position_m[1]), static_cast<double>(j.position_m[2]),
                static_cast<double>(j.orientation_xyzw[0]), static_cast<double>(j.orientation_xyzw[1]),
                static_cast<double>(j.orientation_xyzw[2]), static_cast<double>(j.orientation_xyzw[3]));
  }
  std::printf("\n");
}

void print_json(const proprio_shm_frame& f, const proprio_shm_topology& topo, std::uint64_t lost) {
  std::printf("{\"frame\":%llu,\"sample_time_ns\":%lld,\"publish_time_ns\":%lld,\"lost_before\":%llu,"
              "\"posture\":\"%s\",\"confidence\":%.3f,\"flags\":%u,\"joints\":{",
              static_cast<unsigned long long>(f.frame_number), static_cast<long long>(f.sample_time_ns),
              static_cast<long long>(f.publish_time_ns), static_cast<unsigned long long>(lost),
              proprio::cli::posture_name(f.posture_state), static_cast<double>(f.posture_confidence),
              f.frame_flags);
  for (std::uint32_t i = 0; i < PROPRIO_SHM_JOINT_COUNT; ++i) {
    const proprio_shm_pose& j = f.joints[i];
    std::printf("%s\"%s\":{\"p\":[%.5f,%.5f,%.5f],\"q\":[%.5f,%.5f,%.5f,%.5f],\"flags\":%u}",
                i ? "," : "", topo.bones[i].name, static_cast<double>(j.position_m[0]),
                static_cast<double>(j.position_m[1]), static_cast<double>(j.position_m[2]),
                static_cast<double>(j.orientation_xyzw[0]), static_cast<double>(j.orientation_xyzw[1]),
                static_cast<double>(j.orientation_xyzw[2]), static_cast<double>(j.orientation_xyzw[3]),
                j.flags);
  }
  std::printf("},\"devices\":[");
  for (std::uint32_t i = 0; i < 3; ++i) {
    const proprio_shm_device& d = f.devices[i];
    std::printf("%s{\"status\":%u,\"p\":[%.5f,%.5f,%.5f],\"q\":[%.5f,%.5f,%.5f,%.5f]}", i ? "," : "",
                d.status, static_cast<double>(d.pose.position_m[0]), static_cast<double>(d.pose.position_m[1]),
                static_cast<double>(d.pose.position_m[2]), static_cast<double>(d.pose.orientation_xyzw[0]),
                static_cast<double>(d.pose.orientation_xyzw[1]), static_cast<double>(d.pose.orientation_xyzw[2]),
                static_cast<double>(d.pose.orientation_xyzw[3]));
  }
  std::printf("]}\n");
}

int run_dump(int argc, char** argv) {
  CLI::App app{"Print frames from the shared-memory ring, in order", "proprio dump"};
  std::uint64_t frames = 10;
  std::string format = "csv";
  std::string name = PROPRIO_SHM_DEFAULT_NAME;
  double wait_s = 5.0;
  app.add_option("--frames,-n", frames, "How many frames to print");
  app.add_option("--format", format, "csv or json (one object per line)")->check(CLI::IsMember({"csv", "json"}));
  app.add_option("--shm", name, "Segment name (/dev/shm/<name>)");
  app.add_option("--wait", wait_s, "Seconds to wait for the daemon to appear and for frames");
  CLI11_PARSE(app, argc, argv);

  std::string error;
  proprio_shm_reader* r = proprio::cli::open_ring(name, wait_s, error);
  if (!r) {
    std::fprintf(stderr, "proprio dump: %s\n", error.c_str());
    return 1;
  }
  proprio_shm_topology topo{};
  if (proprio_shm_read_topology(r, &topo) != PROPRIO_SHM_OK) {
    std::fprintf(stderr, "proprio dump: cannot read the topology: %s\n", proprio_shm_last_error(r));
    proprio_shm_close(r);
    return 1;
  }
  if (format == "csv") print_csv_header(topo);
  proprio_shm_frame frame;
  std::uint64_t printed = 0, lost_total = 0;
  auto last_progress = std::chrono::steady_clock::now();
  int rc = 0;
  while (printed < frames) {
    std::uint64_t lost = 0;
    const proprio_shm_status st = proprio_shm_read_next(r, &frame, &lost);
    lost_total += lost;
    if (st == PROPRIO_SHM_OK) {
      format == "csv" ? print_csv(frame) : print_json(frame, topo, lost);
      ++printed;
      last_progress = std::chrono::steady_clock::now();
    } else if (st == PROPRIO_SHM_NO_FRAME || st == PROPRIO_SHM_BUSY || st == PROPRIO_SHM_RESYNCED) {
      if (std::chrono::steady_clock::now() - last_progress > std::chrono::duration<double>(wait_s)) {
        std::fprintf(stderr, "proprio dump: no new frame for %.1f s (%s)\n", wait_s,
                     proprio_shm_check_writer(r, 0, 0) == PROPRIO_SHM_OK ? "writer alive but idle"
                                                                         : proprio_shm_last_error(r));
        rc = 1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    } else {
      std::fprintf(stderr, "proprio dump: %s\n", proprio_shm_last_error(r));
      rc = 1;
      break;
    }
  }
  std::fflush(stdout);
  if (lost_total) std::fprintf(stderr, "proprio dump: %llu frames were lost (reader too slow)\n",
                               static_cast<unsigned long long>(lost_total));
  proprio_shm_close(r);
  return rc;
}

}  // namespace

PROPRIO_COMMAND("dump", "print frames from the shared-memory ring (csv or json)", run_dump);
