// `proprio status`: is propriod running, with what, and is it healthy.
#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/daemon/control.hpp"

namespace {

int status_main(int argc, char** argv) {
  CLI::App app{"Show propriod's state: devices, solver rate, ring, profile"};
  std::string socket;
  bool json = false;
  int timeout_ms = 2000;
  app.add_option("--socket", socket, "Control socket (default: /run/proprio/control, else the session's)");
  app.add_flag("--json", json, "Print the daemon's reply as one JSON line");
  app.add_option("--timeout-ms", timeout_ms, "How long to wait for the reply")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  return proprio::daemon::run_control_command(proprio::daemon::client_control_socket_path(socket),
                                              {{"cmd", "status"}}, json, timeout_ms, stdout, stderr);
}

}  // namespace

PROPRIO_COMMAND("status", "show propriod's state (via the control socket)", status_main);
