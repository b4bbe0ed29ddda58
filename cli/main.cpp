#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>

#include "command.h"

namespace nnfc::cli {
std::vector<Command>& command_registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace nnfc::cli

int main(int argc, char** argv) {
  using namespace nnfc::cli;
  CLI::App app{"nnfc: neural network flight control (train, export, fly, bench, inspect, plot)"};
  app.require_subcommand(1);
  auto& commands = command_registry();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  std::map<CLI::App*, RunFn> runners;
  for (auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    runners[sub] = c.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nnfc: error: %s\n", e.what());
    return 1;
  }
  return 1;
}
