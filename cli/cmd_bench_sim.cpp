// `nnfc bench sim [--json]`: vehicle-steps per second of the batched simulator on 1 and 2 threads.
#include <time.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "command.h"
#include "json_out.h"
#include "data_files.h"
#include "sim/batch.h"
#include "sim/motor_model.h"

namespace nnfc::cli {
namespace {

struct Options {
  std::string robot = data_file("configs/robots/x500.yaml");
  int vehicles = 4096;
  double seconds = 1.0;
  std::string integrator = "rk4";
  std::vector<int> threads{1, 2};
  bool json = false;
};

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Measurement {
  double rate;       // vehicle-steps per wall-clock second
  double cpu_share;  // CPU time this process got / (wall time x threads): < 1 when the machine is busy
};

// Steps the batch repeatedly for at least `seconds`.
Measurement measure(sim::Batch& b, double seconds) {
  using clock = std::chrono::steady_clock;
  for (int k = 0; k < 20; ++k) b.step();  // warm-up: pages, caches, worker threads
  long steps = 0;
  const double cpu0 = process_cpu_seconds();
  const auto t0 = clock::now();
  double elapsed = 0;
  int chunk = 10;
  while (elapsed < seconds) {
    for (int k = 0; k < chunk; ++k) b.step();
    steps += chunk;
    elapsed = std::chrono::duration<double>(clock::now() - t0).count();
    if (elapsed < seconds / 20) chunk *= 2;
  }
  const double cpu = process_cpu_seconds() - cpu0;
  return {static_cast<double>(steps) * b.size() / elapsed, cpu / (elapsed * b.threads())};
}

RegisterBench reg{
    "sim", "Batched simulator throughput (vehicle-steps/s), x500 RK4 by default", [](CLI::App& sub) -> RunFn {
      auto o = std::make_shared<Options>();
      sub.add_option("--robot", o->robot, "Robot config YAML");
      sub.add_option("--vehicles", o->vehicles, "Vehicles in the batch")->check(CLI::Range(1, 1 << 22));
      sub.add_option("--time-s", o->seconds, "Minimum time per measurement")->check(positive_number());
      sub.add_option("--integrator", o->integrator, "rk4 or euler")->check(CLI::IsMember({"rk4", "euler"}));
      sub.add_option("--threads", o->threads, "Thread counts to measure")->check(CLI::Range(1, 256));
      sub.add_flag("--json", o->json, "Print JSON");
      return [o]() {
        const sim::RobotConfig robot = sim::load_robot_config(o->robot);
        sim::SimOptions so;
        so.dt = 0.01;  // Aerial Gym's physics step
        so.integrator = o->integrator == "rk4" ? sim::Integrator::kRk4 : sim::Integrator::kSemiImplicitEuler;
        so.ground = true;
        struct Row {
          int threads;
          Measurement m;
        };
        std::vector<Row> rows;
        for (int t : o->threads) {
          sim::Batch b(robot, o->vehicles, so, t);
          const float hover = static_cast<float>(sim::hover_command(robot, so.gravity));
          for (int i = 0; i < b.size(); ++i) {
            sim::Batch::State s;
            s.position = {0, 0, -1.0f - 0.001f * static_cast<float>(i % 100)};
            b.reset(i, s);
            for (int j = 0; j < b.motor_count(); ++j)
              b.set_command(i, j, hover * (1.0f + 0.01f * static_cast<float>((i + j) % 7 - 3)));
          }
          rows.push_back({t, measure(b, o->seconds)});
        }
        if (o->json) {
          Json results = Json::array();
          for (const Row& r : rows)
            results.push_back({{"threads", r.threads},
                               {"vehicle_steps_per_s", json_num(r.m.rate, 0)},
                               {"cpu_share", json_num(r.m.cpu_share, 3)}});
          print_json({{"bench", "sim"},
                      {"robot", robot.name},
                      {"integrator", o->integrator},
                      {"dt", so.dt},
                      {"vehicles", o->vehicles},
                      {"kernel", sim::step_kernel_name()},
                      {"float", "float32"},
                      {"results", results}});
        } else {
          std::printf("sim bench: %s, %s, %d vehicles, kernel %s\n", robot.name.c_str(), o->integrator.c_str(),
                      o->vehicles, sim::step_kernel_name());
          for (const Row& r : rows)
            std::printf("  %d thread(s): %.2f M vehicle-steps/s (this process got %.0f%% of those threads' CPU time)\n",
                        r.threads, r.m.rate / 1e6, 100 * r.m.cpu_share);
        }
        return 0;
      };
    }};

}  // namespace
}  // namespace nnfc::cli
