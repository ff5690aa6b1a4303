// `proprio profile [get | list | set NAME | save NAME]`: the calibration profile the solver
// uses, kept by propriod in <state_dir>/profiles/NAME.toml.
#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/daemon/control.hpp"

namespace {

int profile_main(int argc, char** argv) {
  CLI::App app{"Show, list, switch or save the calibration profile (body measurements)"};
  app.require_subcommand(0, 1);
  app.fallthrough();  // `proprio profile set NAME --socket P`: options after the subcommand too
  std::string socket;
  bool json = false;
  std::string name;
  app.add_option("--socket", socket, "Control socket (default: /run/proprio/control, else the session's)");
  app.add_flag("--json", json, "Print the daemon's reply as one JSON line");
  app.add_subcommand("get", "Show the active profile (the default)");
  CLI::App* list = app.add_subcommand("list", "List the stored profiles");
  CLI::App* set = app.add_subcommand("set", "Switch to a stored profile (also after a restart)");
  set->add_option("name", name, "Profile name")->required();
  CLI::App* save = app.add_subcommand("save", "Store the body the solver uses now under NAME (and make it active)");
  save->add_option("name", name, "Profile name: letters, digits, '_' or '-'")->required();
  CLI11_PARSE(app, argc, argv);
  nlohmann::json request{{"cmd", "profile"}, {"action", "get"}};
  if (list->parsed()) request["action"] = "list";
  for (CLI::App* named : {set, save}) {
    if (!named->parsed()) continue;
    request["action"] = named->get_name();
    request["name"] = name;
  }
  return proprio::daemon::run_control_command(proprio::daemon::client_control_socket_path(socket), request,
                                              json, 3000, stdout, stderr);
}

}  // namespace

PROPRIO_COMMAND("profile", "show, list, switch or save the calibration profile (via the control socket)", profile_main);
