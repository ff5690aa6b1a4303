// `proprio watch`: a live terminal view of the ring — frame rate, age of the newest frame,
// writer liveness, posture, devices and a few joints — until Ctrl-C or --seconds.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <string>
#include <thread>

#include "command.hpp"
#include "shm_client.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

const char* device_label(std::uint32_t i) {
  static const char* const kLabels[] = {"head", "left", "right", "tracker3", "tracker4",
                                        "tracker5", "tracker6", "tracker7"};
  return kLabels[i];
}

void print_joint(const proprio_shm_topology& topo, const proprio_shm_frame& f, std::uint32_t i) {
  const proprio_shm_pose& j = f.joints[i];
  std::printf("  %-14s %+7.3f %+7.3f %+7.3f\n", topo.bones[i].name, static_cast<double>(j.position_m[0]),
              static_cast<double>(j.position_m[1]), static_cast<double>(j.position_m[2]));
}

int run_watch(int argc, char** argv) {
  CLI::App app{"Live view of the shared-memory ring", "proprio watch"};
  std::string name = PROPRIO_SHM_DEFAULT_NAME;
  double seconds = 0.0;
  double wait_s = 10.0;
  double refresh_s = 0.25;
  app.add_option("--shm", name, "Segment name (/dev/shm/<name>)");
  app.add_option("--seconds", seconds, "Stop after this many seconds (0: until Ctrl-C)");
  app.add_option("--wait", wait_s, "Seconds to wait for the daemon to appear");
  app.add_option("--refresh", refresh_s, "Seconds between screen updates");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::string error;
  proprio_shm_reader* r = proprio::cli::open_ring(name, wait_s, error);
  if (!r) {
    std::fprintf(stderr, "proprio watch: %s\n", error.c_str());
    return 1;
  }
  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  proprio_shm_topology topo{};
  proprio_shm_frame frame{};
  std::uint64_t last_number = 0;
  std::int64_t last_t = now_ns();
  bool have_last = false;
  int rc = 0;
  while (!g_stop) {
    if (seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(seconds)) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(refresh_s));
    const std::int64_t t = now_ns();
    const proprio_shm_status live = proprio_shm_check_writer(r, t, 0);
    if (live == PROPRIO_SHM_CLOSED) {
      std::printf("writer closed '%s'; waiting for it to come back...\n", name.c_str());
      std::fflush(stdout);
      if (proprio_shm_reopen(r) != PROPRIO_SHM_OK) continue;
      have_last = false;
    }
    if (live == PROPRIO_SHM_RESYNCED) have_last = false;
    proprio_shm_read_topology(r, &topo);
    const proprio_shm_status st = proprio_shm_read_latest(r, &frame);
    if (st != PROPRIO_SHM_OK) {
      std::printf("no frame yet (%s)\n", proprio_shm_status_string(st));
      std::fflush(stdout);
      continue;
    }
    const double fps = have_last ? static_cast<double>(frame.frame_number - last_number) /
                                       (static_cast<double>(t - last_t) * 1e-9)
                                 : 0.0;
    last_number = frame.frame_number;
    last_t = t;
    have_last = true;
    const proprio_shm_header* h = proprio_shm_header_of(r);
    const double age_ms = static_cast<double>(t - frame.publish_time_ns) * 1e-6;
    const double beat_ms =
        static_cast<double>(t - __atomic_load_n(&h->heartbeat_ns, __ATOMIC_ACQUIRE)) * 1e-6;
    if (tty) std::printf("\x1b[H\x1b[2J");
    std::printf("proprio watch  /dev/shm/%s  pid %u  generation %016llx  %s\n", name.c_str(),
                h->writer_pid, static_cast<unsigned long long>(proprio_shm_generation(r)),
                live == PROPRIO_SHM_OK ? "LIVE" : proprio_shm_last_error(r));
    std::printf("frame %-9llu  %6.1f fps  newest frame %.2f ms old  heartbeat %.0f ms ago\n",
                static_cast<unsigned long long>(frame.frame_number), fps, age_ms, beat_ms);
    std::printf("posture %-6s (confidence %.2f)  height %.2f m  arm span %.2f m  %s\n",
                proprio::cli::posture_name(frame.posture_state),
                static_cast<double>(frame.posture_confidence), static_cast<double>(topo.height_m),
                static_cast<double>(topo.arm_span_m), topo.calibrated ? "calibrated" : "default body");
    for (std::uint32_t i = 0; i < topo.device_count && i < PROPRIO_SHM_DEVICE_COUNT; ++i) {
      const proprio_shm_device& d = frame.devices[i];
      if (topo.devices[i].name[0] == '\0') continue;
      std::printf("  %-6s %-18s %-12s pos %+6.2f %+6.2f %+6.2f%s\n", device_label(i),
                  topo.devices[i].product, (d.status & PROPRIO_SHM_DEV_CONNECTED) ? "connected" : "DISCONNECTED",
                  static_cast<double>(d.pose.position_m[0]), static_cast<double>(d.pose.position_m[1]),
                  static_cast<double>(d.pose.position_m[2]),
                  (d.status & PROPRIO_SHM_DEV_POSITION_INFERRED) ? " (inferred)" : "");
    }
    std::printf("joints (world, m):        x       y       z\n");
    for (std::uint32_t i : {0u, 5u, 9u, 13u, 16u, 20u}) print_joint(topo, frame, i);
    if (!tty) std::printf("\n");
    std::fflush(stdout);
    if (live == PROPRIO_SHM_STALE) rc = 1;
  }
  proprio_shm_close(r);
  return g_stop ? 0 : rc;
}

}  // namespace

PROPRIO_COMMAND("watch", "live terminal view of the ring (rate, latency, posture, joints)", run_watch);
