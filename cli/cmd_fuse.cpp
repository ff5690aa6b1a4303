// `proprio fuse`: runs the orientation filter over a recorded BROAD-format CSV, causally, one
// sample at a time, and writes the sensor -> ENU orientation after each sample.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/fusion/broad_csv.hpp"
#include "proprio/fusion/imu_filter.hpp"

namespace {

int run_fuse(int argc, char** argv) {
  CLI::App app{"Fuse a recorded IMU trial (BROAD CSV, gzip or plain) into orientations", "fuse"};
  std::string in_path;
  std::string out_path;
  bool no_mag = false;
  app.add_option("--in", in_path, "trial CSV[.gz]: t,gyr_*,acc_*,mag_* [,gt_*]")->required();
  app.add_option("--out", out_path, "estimate CSV: t,qw,qx,qy,qz (sensor -> ENU)")->required();
  app.add_flag("--no-mag", no_mag, "6D: ignore the magnetometer");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  proprio::fusion::BroadTrial trial;
  std::string error;
  if (!proprio::fusion::read_broad_csv(in_path, &trial, &error)) {
    std::fprintf(stderr, "proprio fuse: %s\n", error.c_str());
    return 1;
  }
  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "proprio fuse: cannot write '%s'\n", out_path.c_str());
    return 1;
  }
  proprio::fusion::ImuFilter filter;
  filter.set_use_mag(!no_mag);
  std::fprintf(out, "t,qw,qx,qy,qz\n");
  for (const auto& s : trial.samples) {
    filter.update(s);
    const glm::quat q = no_mag ? filter.quat_6d() : filter.quat_9d();
    std::fprintf(out, "%.4f,%.7f,%.7f,%.7f,%.7f\n", static_cast<double>(s.t_ns) * 1e-9,
                 static_cast<double>(q.w), static_cast<double>(q.x), static_cast<double>(q.y),
                 static_cast<double>(q.z));
  }
  if (std::fclose(out) != 0) {
    std::fprintf(stderr, "proprio fuse: error writing '%s'\n", out_path.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

PROPRIO_COMMAND("fuse", "fuse a recorded IMU trial into orientations (BROAD CSV)", run_fuse);
