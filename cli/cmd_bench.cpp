// `nnfc bench <name> [--json]`: the benchmarks that other files register with RegisterBench.
#include <algorithm>
#include <map>
#include <memory>

#include "command.h"

namespace nnfc::cli {

std::vector<Command>& bench_registry() {
  static std::vector<Command> benches;
  return benches;
}

namespace {
RegisterCommand reg{
    "bench", "Benchmarks: sim, nn, m7, ... (nnfc bench <name> --help)", [](CLI::App& sub) -> RunFn {
      sub.require_subcommand(1);
      auto& benches = bench_registry();
      std::sort(benches.begin(), benches.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
      auto runners = std::make_shared<std::map<CLI::App*, RunFn>>();
      for (auto& b : benches) {  // add first: in `m[add()] = setup(get())` the right side runs first (C++17)
        CLI::App* app = sub.add_subcommand(b.name, b.description);
        (*runners)[app] = b.setup(*app);
      }
      return [runners]() {
        for (auto& [app, run] : *runners)
          if (app->parsed()) return run();
        return 1;
      };
    }};
}  // namespace
}  // namespace nnfc::cli
