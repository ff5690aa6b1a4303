// Subcommand registry of the `proprio` CLI: each cmd_*.cpp defines one function and
// registers it with PROPRIO_COMMAND, so commands stay independent files.
#pragma once

#include <span>
#include <string_view>

namespace proprio::cli {

// argv[0] is the subcommand name; returns the process exit code.
using CommandFn = int (*)(int argc, char** argv);

struct Command {
  std::string_view name;
  std::string_view summary;
  CommandFn run;
};

bool register_command(const Command& command);
std::span<const Command> commands();

}  // namespace proprio::cli

#define PROPRIO_CLI_CONCAT2(a, b) a##b
#define PROPRIO_CLI_CONCAT(a, b) PROPRIO_CLI_CONCAT2(a, b)
#define PROPRIO_COMMAND(name, summary, fn)                                              \
  [[maybe_unused]] static const bool PROPRIO_CLI_CONCAT(proprio_command_registered_, \
                                                        __LINE__) =                     \
      ::proprio::cli::register_command({name, summary, fn})
