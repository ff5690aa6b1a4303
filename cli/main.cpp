// `proprio`: control and inspection CLI. Dispatches to the subcommands registered in cmd_*.cpp.
#include <algorithm>
#include <cstdio>
#include <string_view>
#include <vector>

#include "command.hpp"

namespace proprio::cli {
namespace {
std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace

bool register_command(const Command& command) {
  registry().push_back(command);
  return true;
}

std::span<const Command> commands() {
  auto& r = registry();
  std::sort(r.begin(), r.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  return r;
}
}  // namespace proprio::cli

static void usage(std::FILE* out) {
  std::fprintf(out, "usage: proprio <command> [options]   (proprio <command> --help for details)\n\ncommands:\n");
  for (const auto& c : proprio::cli::commands()) {
    std::fprintf(out, "  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  }
}

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string_view name = argv[1];
  if (name == "-h" || name == "--help" || name == "help") {
    usage(stdout);
    return 0;
  }
  for (const auto& c : proprio::cli::commands()) {
    if (c.name == name) {
      // CLI11 reports a bad option with its own codes (100+); scripts expect 2 for usage errors.
      const int rc = c.run(argc - 1, argv + 1);
      return rc >= 100 ? 2 : rc;
    }
  }
  std::fprintf(stderr, "proprio: unknown command '%s'\n", argv[1]);
  usage(stderr);
  return 2;
}
