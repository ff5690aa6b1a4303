// `proprio calibrate [tpose|gyro]`: body measurements from a T-pose, or gyro biases while still.
#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/daemon/control.hpp"

namespace {

int calibrate_main(int argc, char** argv) {
  CLI::App app{"Calibrate: 'tpose' (stand straight, arms out: height, arm span, mounting) or "
               "'gyro' (put the devices down, keep them still: gyro biases)"};
  std::string kind = "tpose";
  std::string device;
  std::string socket;
  bool json = false;
  int timeout_ms = 30000;
  app.add_option("kind", kind, "tpose or gyro")->check(CLI::IsMember({"tpose", "gyro"}));
  app.add_option("--device", device, "Only this device (VID:PID, serial:..., name:...); gyro only");
  app.add_option("--socket", socket, "Control socket (default: /run/proprio/control, else the session's)");
  app.add_flag("--json", json, "Print the daemon's reply as one JSON line");
  app.add_option("--timeout-ms", timeout_ms, "How long the calibration may take")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  nlohmann::json request{{"cmd", "calibrate"}, {"kind", kind}};
  if (!device.empty()) request["device"] = device;
  return proprio::daemon::run_control_command(proprio::daemon::client_control_socket_path(socket), request,
                                              json, timeout_ms, stdout, stderr);
}

}  // namespace

PROPRIO_COMMAND("calibrate", "T-pose or gyro-bias calibration (via the control socket)", calibrate_main);
