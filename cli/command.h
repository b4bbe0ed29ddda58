// The `nnfc` command line is a set of subcommands; each lives in its own cli/cmd_*.cpp and registers
// itself here at static-initialization time, so adding a command touches no other file.
#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace nnfc::cli {

// setup() adds the subcommand's options to `sub` and returns the function that runs it (exit status).
using RunFn = std::function<int()>;
using SetupFn = std::function<RunFn(CLI::App& sub)>;

// A number > 0 (CLI::PositiveNumber's message prints the largest double as the range's end).
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != 0 || !(v > 0) || !std::isfinite(v))
          return "must be a number > 0, not '" + text + "'";
        return {};
      },
      "> 0", "POSITIVE");
}

struct Command {
  std::string name;
  std::string description;
  SetupFn setup;
};

std::vector<Command>& command_registry();

struct RegisterCommand {
  RegisterCommand(std::string name, std::string description, SetupFn setup) {
    command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

// `nnfc bench <name>`: benchmarks register the same way (cli/cmd_bench.cpp nests them under "bench").
std::vector<Command>& bench_registry();

struct RegisterBench {
  RegisterBench(std::string name, std::string description, SetupFn setup) {
    bench_registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace nnfc::cli
