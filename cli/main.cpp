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
  CLI::App app{
      "nnfc: neural network flight control. Every command: nnfc <command> --help.\n"
      "Exit status: 0 done; 1 an error in the options or files (the message names them); 2 the run failed "
      "its purpose (fly: the flight failed; robustness: a flight failed; eval: the policy is below the quality bar); "
      "3 fly: a failsafe took over"};
  app.require_subcommand(1);
  auto& commands = command_registry();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  std::map<CLI::App*, RunFn> runners;
  for (auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    runners[sub] = c.setup(*sub);
  }
  if (argc < 2) {  // no command: the list of them
    std::fputs(app.help().c_str(), stdout);
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, or the error naming the option
    return code == 0 ? 0 : 1;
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
