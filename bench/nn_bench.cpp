// Google Benchmark: ns per inference of the PX4 X500 policy through firmware/nn, against the same
// network as a plain triple loop (bench/nn_plain_loop.h). Both read the same inputs.
#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <vector>

#include "nn/nn.h"
#include "nn_plain_loop.h"

namespace {

struct Fixture {
  std::vector<uint8_t> storage;
  nnfc::nn::Model model;
  nnfc::nn::Interpreter interp;
  alignas(16) uint8_t arena[4096];
  std::vector<float> inputs;  // 64 observations of 15 floats
  Fixture() {
    const std::string path = std::string(NNFC_SOURCE_DIR) + "/models/x500_ppo.tflite";  // nnfc's X500 policy
    std::ifstream f(path, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), {});
    storage.assign(bytes.size() + 16, 0);
    uint8_t* p = storage.data() + (16 - reinterpret_cast<uintptr_t>(storage.data()) % 16) % 16;
    std::copy(bytes.begin(), bytes.end(), p);
    nnfc::nn::Error e;
    if (model.open(p, bytes.size(), &e) != nnfc::nn::Status::kOk) throw std::runtime_error(path + ": " + e.message);
    if (interp.init(model, arena, sizeof arena, &e) != nnfc::nn::Status::kOk) throw std::runtime_error(e.message);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    inputs.resize(64 * 15);
    for (float& v : inputs) v = u(rng);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_NnEngineX500(benchmark::State& state) {
  Fixture& f = fixture();
  float* in = f.interp.input_f32(0);
  size_t k = 0;
  for (auto _ : state) {
    std::copy_n(&f.inputs[(k++ & 63) * 15], 15, in);
    f.interp.invoke();
    benchmark::DoNotOptimize(f.interp.output_f32(0)[0]);
  }
}
BENCHMARK(BM_NnEngineX500);

void BM_PlainLoopX500(benchmark::State& state) {
  Fixture& f = fixture();
  nnfc::bench::PlainMlp mlp;
  if (!mlp.from_model(f.model)) {
    state.SkipWithError("not a float MLP");
    return;
  }
  size_t k = 0;
  for (auto _ : state) {
    const float* y = mlp.run(&f.inputs[(k++ & 63) * 15]);
    benchmark::DoNotOptimize(y[0]);
  }
}
BENCHMARK(BM_PlainLoopX500);

void BM_NnOpenX500(benchmark::State& state) {  // verification + planning, once per boot on the target
  Fixture& f = fixture();
  const uint8_t* p = f.storage.data() + (16 - reinterpret_cast<uintptr_t>(f.storage.data()) % 16) % 16;
  static nnfc::nn::Model m;
  for (auto _ : state) benchmark::DoNotOptimize(m.open(p, 15088));
}
BENCHMARK(BM_NnOpenX500);

}  // namespace

BENCHMARK_MAIN();
