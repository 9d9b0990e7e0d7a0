// dockpilot: command-line front end. Each subcommand lives in its own source file and registers
// itself in the table below.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "Commands.hpp"

int main(int argc, char** argv) {
  const auto& cmds = dockpilot::cli::commands();
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "help") == 0) {
    std::fprintf(stderr, "usage: dockpilot <command> [args]\n\ncommands:\n");
    for (const auto& c : cmds) std::fprintf(stderr, "  %-10s %s\n", c.name, c.summary);
    return argc < 2 ? 2 : 0;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : cmds) {
    if (std::strcmp(argv[1], c.name) == 0) return c.run(args);
  }
  std::fprintf(stderr, "dockpilot: unknown command '%s' (try 'dockpilot help')\n", argv[1]);
  return 2;
}
