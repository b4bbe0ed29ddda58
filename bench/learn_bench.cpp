// learn: where training time goes. MLP forward/backward on the deployed actor shape and the critic
// (batch of columns as PPO feeds them), and one position-task environment step (simulation + task).
#include <benchmark/benchmark.h>

#include <random>

#include "learn/mlp.h"
#ifdef NNFC_LEARN_HAVE_SIM
#include "learn/position_task.h"
#include "sim/robot_config.h"
#endif

using namespace nnfc::learn;

static Mlp make(std::vector<int> sizes) {
  std::mt19937_64 rng(1);
  Mlp m(std::move(sizes), Activation::Relu, Activation::None);
  m.init(rng);
  return m;
}

static void BM_ActorForward(benchmark::State& st) {
  const Mlp m = make({15, 64, 32, 4});
  Mat X = Mat::Random(15, st.range(0));
  Mlp::Cache c;
  for (auto _ : st) benchmark::DoNotOptimize(m.forward(X, c).data());
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
static void BM_ActorForwardBackward(benchmark::State& st) {
  const Mlp m = make({15, 64, 32, 4});
  Mat X = Mat::Random(15, st.range(0)), dY = Mat::Random(4, st.range(0));
  Mlp::Cache c;
  std::vector<float> g(m.num_params());
  for (auto _ : st) {
    m.forward(X, c);
    m.backward(c, dY, g.data());
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
static void BM_CriticForwardBackward(benchmark::State& st) {
  const Mlp m = make({15, 64, 64, 1});
  Mat X = Mat::Random(15, st.range(0)), dY = Mat::Random(1, st.range(0));
  Mlp::Cache c;
  std::vector<float> g(m.num_params());
  for (auto _ : st) {
    m.forward(X, c);
    m.backward(c, dY, g.data());
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
BENCHMARK(BM_ActorForward)->Arg(512)->Arg(4096);
BENCHMARK(BM_ActorForwardBackward)->Arg(512)->Arg(4096);
BENCHMARK(BM_CriticForwardBackward)->Arg(512)->Arg(4096);

#ifdef NNFC_LEARN_HAVE_SIM
static void BM_PositionEnvStep(benchmark::State& st) {
  const auto robot = nnfc::sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/x500.yaml");
  TaskConfig task;
  const int n = static_cast<int>(st.range(0));
  PositionEnv env(robot, task, n, 1, static_cast<int>(st.range(1)));
  std::vector<float> obs(static_cast<std::size_t>(n) * kObsSize), act(static_cast<std::size_t>(n) * kActSize, 0.01f), rew(n);
  std::vector<std::uint8_t> done(n), tout(n);
  env.reset(1, obs.data());
  for (auto _ : st) env.step(act.data(), obs.data(), rew.data(), done.data(), tout.data());
  st.SetItemsProcessed(st.iterations() * n);  // policy steps (each = task.sim_substeps physics steps)
}
BENCHMARK(BM_PositionEnvStep)->Args({4096, 1})->Args({4096, 2});
#endif

BENCHMARK_MAIN();
