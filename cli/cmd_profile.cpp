// `proprio profile [get | set NAME | list]`: which calibration profile the solver uses.
#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/daemon/control.hpp"

namespace {

int profile_main(int argc, char** argv) {
  CLI::App app{"Show, list or switch the calibration profile (body measurements)"};
  app.require_subcommand(0, 1);
  app.fallthrough();  // `proprio profile set NAME --socket P`: options after the subcommand too
  std::string socket;
  bool json = false;
  std::string name;
  app.add_option("--socket", socket, "Control socket (default: /run/proprio/control, else the session's)");
  app.add_flag("--json", json, "Print the daemon's reply as one JSON line");
  app.add_subcommand("get", "Show the active profile (the default)");
  CLI::App* list = app.add_subcommand("list", "List the stored profiles");
  CLI::App* set = app.add_subcommand("set", "Switch to a stored profile");
  set->add_option("name", name, "Profile name")->required();
  CLI11_PARSE(app, argc, argv);
  nlohmann::json request{{"cmd", "profile"}, {"action", "get"}};
  if (list->parsed()) request["action"] = "list";
  if (set->parsed()) {
    request["action"] = "set";
    request["name"] = name;
  }
  return proprio::daemon::run_control_command(proprio::daemon::client_control_socket_path(socket), request,
                                              json, 2000, stdout, stderr);
}

}  // namespace

PROPRIO_COMMAND("profile", "show, list or switch the calibration profile (via the control socket)", profile_main);
