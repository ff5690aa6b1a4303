// `proprio calibrate [tpose|gyro]`: body measurements from the next held T-pose (or set by
// hand with --height/--arm-span), or gyro biases once the devices lie still.
#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/daemon/control.hpp"

namespace {

int calibrate_main(int argc, char** argv) {
  CLI::App app{"Calibrate: 'tpose' (stand straight, arms out, still for 1 s: height and arm span; or set "
               "them with --height/--arm-span) or 'gyro' (put the devices down, keep them still: gyro biases)"};
  std::string kind = "tpose";
  std::string device;
  std::string socket;
  bool json = false;
  double timeout_s = 0.0;
  float height_m = 0.0f, arm_span_m = 0.0f;
  app.add_option("kind", kind, "tpose or gyro")->check(CLI::IsMember({"tpose", "gyro"}));
  app.add_option("--height", height_m, "tpose: set the stature by hand, metres (no T-pose needed)");
  app.add_option("--arm-span", arm_span_m, "tpose: set the wrist-to-wrist T-pose span by hand, metres");
  app.add_option("--device", device, "Only this device (VID:PID, serial:..., name:...); gyro only");
  app.add_option("--socket", socket, "Control socket (default: /run/proprio/control, else the session's)");
  app.add_flag("--json", json, "Print the daemon's reply as one JSON line");
  app.add_option("--timeout", timeout_s, "How long propriod waits for the T-pose or for rest, seconds "
                 "(default 20 for tpose, 10 for gyro)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  nlohmann::json request{{"cmd", "calibrate"}, {"kind", kind}};
  if (!device.empty()) request["device"] = device;
  if (height_m > 0.0f) request["height_m"] = height_m;
  if (arm_span_m > 0.0f) request["arm_span_m"] = arm_span_m;
  if (timeout_s <= 0.0) timeout_s = kind == "tpose" ? 20.0 : 10.0;
  request["timeout_s"] = timeout_s;
  if (height_m <= 0.0f && arm_span_m <= 0.0f) {
    std::fprintf(stderr, kind == "tpose" ? "proprio calibrate: stand straight, arms out to the sides, still for 1 s...\n"
                                         : "proprio calibrate: put the devices down and keep them still...\n");
  }
  const int wait_ms = static_cast<int>(timeout_s * 1000.0) + 5000;  // propriod answers first
  return proprio::daemon::run_control_command(proprio::daemon::client_control_socket_path(socket), request, json,
                                              wait_ms, stdout, stderr);
}

}  // namespace

PROPRIO_COMMAND("calibrate", "T-pose or gyro-bias calibration (via the control socket)", calibrate_main);
