// `nnfc bench nn [--json] [--model FILE]`: host ns per inference of firmware/nn on a float MLP policy
// (default the PX4 X500 one) against the same network as a plain triple loop, measured in one run.
// The Cortex-M7 instruction count comes from the m7 benchmark (QEMU), not from here.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../bench/nn_plain_loop.h"
#include "command.h"
#include "json_out.h"
#include "data_files.h"
#include "export/tflite_file.h"
#include "nn/nn.h"

namespace nnfc::cli {
namespace {

struct Options {
  std::string model = data_file("models/x500_ppo.tflite");
  double seconds = 0.3;
  bool json = false;
};

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Timing {
  double wall_ns, cpu_ns;  // medians over 7 repetitions
};

// ns per call of f(i): wall clock and this thread's CPU time (the latter is what to compare on a
// shared, loaded machine), each repetition at least seconds/7 of wall time.
template <typename F>
Timing ns_per_call(F&& f, double seconds) {
  using clock = std::chrono::steady_clock;
  for (int i = 0; i < 1000; ++i) f(i);  // warm-up
  std::vector<double> wall, cpu;
  for (int r = 0; r < 7; ++r) {
    long n = 0, chunk = 1000;
    const auto t0 = clock::now();
    const double c0 = thread_cpu_seconds();
    double el = 0;
    while (el < seconds / 7) {
      for (long i = 0; i < chunk; ++i) f(int(n + i));
      n += chunk;
      el = std::chrono::duration<double>(clock::now() - t0).count();
    }
    wall.push_back(el * 1e9 / double(n));
    cpu.push_back((thread_cpu_seconds() - c0) * 1e9 / double(n));
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[3], cpu[3]};
}

RegisterBench reg{
    "nn", "Host ns per inference: nn engine vs a plain loop (PX4 X500 policy by default)", [](CLI::App& sub) -> RunFn {
      auto o = std::make_shared<Options>();
      sub.add_option("--model", o->model, "Float MLP model (.tflite)");
      sub.add_option("--time-s", o->seconds, "Time per measurement")->check(positive_number());
      sub.add_flag("--json", o->json, "Print JSON");
      return [o]() {
        const exporter::TfliteModel file = exporter::open_tflite(o->model);
        const nn::Model* model = file.model.get();
        nn::Error err;
        std::vector<uint8_t> arena_storage(model->arena_bytes() + 16);
        uint8_t* arena = arena_storage.data() + (16 - reinterpret_cast<uintptr_t>(arena_storage.data()) % 16) % 16;
        nn::Interpreter interp;
        if (interp.init(*model, arena, model->arena_bytes(), &err) != nn::Status::kOk)
          throw std::runtime_error(err.message);
        bench::PlainMlp mlp;
        if (!mlp.from_model(*model) || model->input(0).type != nn::TensorType::kFloat32)
          throw std::runtime_error(o->model + ": not a float32 MLP (FULLY_CONNECTED layers), nothing to compare");
        const size_t n_in = model->input(0).num_elements, n_out = model->output(0).num_elements;
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        std::vector<float> inputs(64 * n_in);
        for (float& v : inputs) v = u(rng);
        // Same outputs first (float rounding only): the comparison is between equal computations.
        double max_diff = 0;
        for (int k = 0; k < 64; ++k) {
          std::copy_n(&inputs[size_t(k) * n_in], n_in, interp.input_f32(0));
          interp.invoke();
          const float* y = mlp.run(&inputs[size_t(k) * n_in]);
          for (size_t i = 0; i < n_out; ++i)
            max_diff = std::max(max_diff, double(std::fabs(y[i] - interp.output_f32(0)[i])));
        }
        volatile float sink = 0;
        float* x = interp.input_f32(0);
        const Timing engine = ns_per_call(
            [&](int i) {
              std::copy_n(&inputs[size_t(i & 63) * n_in], n_in, x);
              interp.invoke();
              sink = interp.output_f32(0)[0];
            },
            o->seconds);
        const Timing plain = ns_per_call([&](int i) { sink = mlp.run(&inputs[size_t(i & 63) * n_in])[0]; }, o->seconds);
        (void)sink;
        const std::string name = o->model.substr(o->model.find_last_of('/') + 1);
        if (o->json) {
          print_json({{"bench", "nn"},
                      {"model", name},
                      {"host_ns_per_inference", json_num(engine.cpu_ns, 1)},
                      {"plain_loop_ns_per_inference", json_num(plain.cpu_ns, 1)},
                      {"ratio_engine_over_plain", json_num(engine.cpu_ns / plain.cpu_ns, 3)},
                      {"host_wall_ns_per_inference", json_num(engine.wall_ns, 1)},
                      {"plain_loop_wall_ns_per_inference", json_num(plain.wall_ns, 1)},
                      {"macs", model->macs()},
                      {"arena_bytes", model->arena_bytes()},
                      {"max_abs_output_diff", json_num(max_diff)}});
        } else {
          std::printf(
              "%s: nn engine %.1f ns/inference, plain loop %.1f ns/inference (thread CPU time; ratio %.2f); "
              "wall clock %.1f vs %.1f ns; %llu MACs, arena %zu B, max |diff| %.3g\n",
              name.c_str(), engine.cpu_ns, plain.cpu_ns, engine.cpu_ns / plain.cpu_ns, engine.wall_ns, plain.wall_ns,
              (unsigned long long)model->macs(), model->arena_bytes(), max_diff);
        }
        return 0;
      };
    }};

}  // namespace
}  // namespace nnfc::cli
