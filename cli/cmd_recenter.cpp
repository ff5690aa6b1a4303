// `proprio recenter`: make the direction the user faces now the avatar's forward (-Z).
#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/daemon/control.hpp"

namespace {

int recenter_main(int argc, char** argv) {
  CLI::App app{"Reset heading: the direction the headset faces now becomes forward"};
  std::string socket;
  bool json = false;
  app.add_option("--socket", socket, "Control socket (default: /run/proprio/control, else the session's)");
  app.add_flag("--json", json, "Print the daemon's reply as one JSON line");
  CLI11_PARSE(app, argc, argv);
  return proprio::daemon::run_control_command(proprio::daemon::client_control_socket_path(socket),
                                              {{"cmd", "recenter"}}, json, 2000, stdout, stderr);
}

}  // namespace

PROPRIO_COMMAND("recenter", "make the current heading forward (via the control socket)", recenter_main);
