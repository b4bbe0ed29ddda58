// learn: where training time goes. MLP forward/backward on the deployed actor shape and the critic
// (batch of columns as PPO feeds them), and one position-task environment step (simulation + task).
// The *Eigen benchmarks run the same layers through Eigen's products (what learn/mlp.cpp used before its
// own kernels) for a ratio in one run; BM_Gemm* time each kernel on each ISA path (arg 0 = learn::gemm::Isa).
#include <benchmark/benchmark.h>

#include <random>

#include "learn/gemm.h"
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
// Eigen-product baseline: forward and backward of a ReLU MLP with a linear output, as mlp.cpp did it.
struct EigenNet {
  std::vector<Mat> W;
  std::vector<Vec> b;
  std::vector<Mat> a;
  Mat cur, prev;
  explicit EigenNet(const Mlp& m) {
    std::size_t off = 0;
    for (int l = 0; l < m.num_layers(); ++l) {
      const int o = m.sizes()[l + 1], i = m.sizes()[l];
      W.push_back(Eigen::Map<const Mat>(m.params().data() + off, o, i));
      off += static_cast<std::size_t>(o) * i;
      b.push_back(Eigen::Map<const Vec>(m.params().data() + off, o));
      off += o;
    }
    a.resize(W.size() + 1);
  }
  const Mat& forward(const Mat& X) {
    a[0] = X;
    for (std::size_t l = 0; l < W.size(); ++l) {
      a[l + 1].resize(W[l].rows(), X.cols());
      a[l + 1].noalias() = W[l] * a[l];
      a[l + 1].colwise() += b[l];
      if (l + 1 < W.size()) a[l + 1] = a[l + 1].cwiseMax(0.f);
    }
    return a.back();
  }
  void backward(const Mat& dY, std::vector<Mat>& gW) {
    cur = dY;
    for (int l = static_cast<int>(W.size()) - 1; l >= 0; --l) {
      if (l + 1 < static_cast<int>(W.size())) {
        float* pd = cur.data();
        const float* py = a[l + 1].data();
        for (Eigen::Index i = 0; i < cur.size(); ++i) pd[i] = py[i] > 0.f ? pd[i] : 0.f;
      }
      gW[l].noalias() += cur * a[l].transpose();
      if (l > 0) {
        prev.resize(W[l].cols(), cur.cols());
        prev.noalias() = W[l].transpose() * cur;
        std::swap(cur, prev);
      }
    }
  }
};

static void eigen_forward_backward(benchmark::State& st, std::vector<int> sizes, bool backward) {
  const Mlp m = make(sizes);
  EigenNet e(m);
  Mat X = Mat::Random(sizes.front(), st.range(0)), dY = Mat::Random(sizes.back(), st.range(0));
  std::vector<Mat> gW;
  for (const auto& w : e.W) gW.push_back(Mat::Zero(w.rows(), w.cols()));
  for (auto _ : st) {
    benchmark::DoNotOptimize(e.forward(X).data());
    if (backward) e.backward(dY, gW);
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
static void BM_ActorForwardEigen(benchmark::State& st) { eigen_forward_backward(st, {15, 64, 32, 4}, false); }
static void BM_ActorForwardBackwardEigen(benchmark::State& st) { eigen_forward_backward(st, {15, 64, 32, 4}, true); }
static void BM_CriticForwardBackwardEigen(benchmark::State& st) { eigen_forward_backward(st, {15, 64, 64, 1}, true); }

// One kernel call per iteration on a given ISA path: args {isa, m, k, n}; items = multiply-adds.
static bool skip_isa(benchmark::State& st) {
  for (auto i : gemm::runnable_isas())
    if (static_cast<int>(i) == st.range(0)) return false;
  st.SkipWithError("ISA path not available on this CPU");
  return true;
}
static void BM_GemmDense(benchmark::State& st) {
  if (skip_isa(st)) return;
  const auto isa = static_cast<gemm::Isa>(st.range(0));
  const int m = static_cast<int>(st.range(1)), k = static_cast<int>(st.range(2)), n = static_cast<int>(st.range(3));
  Mat A = Mat::Random(m, k), X = Mat::Random(k, n), Y(m, n);
  Vec b = Vec::Random(m);
  for (auto _ : st) {
    gemm::dense(isa, A.data(), m, false, m, k, X.data(), k, n, b.data(), true, Y.data(), m);
    benchmark::DoNotOptimize(Y.data());
  }
  st.SetItemsProcessed(st.iterations() * m * k * n);
}
static void BM_GemmOuter(benchmark::State& st) {
  if (skip_isa(st)) return;
  const auto isa = static_cast<gemm::Isa>(st.range(0));
  const int m = static_cast<int>(st.range(1)), k = static_cast<int>(st.range(2)), n = static_cast<int>(st.range(3));
  Mat D = Mat::Random(m, n), A = Mat::Random(k, n), G = Mat::Zero(m, k);
  for (auto _ : st) {
    gemm::accumulate_outer(isa, D.data(), m, A.data(), k, m, k, n, G.data(), m);
    benchmark::DoNotOptimize(G.data());
  }
  st.SetItemsProcessed(st.iterations() * m * k * n);
}
static void gemm_shapes(benchmark::internal::Benchmark* b) {
  for (int isa = 0; isa < 3; ++isa)
    for (auto s : std::vector<std::vector<int64_t>>{{64, 15}, {64, 64}, {32, 64}, {4, 32}, {1, 64}})
      b->Args({isa, s[0], s[1], 512});
}
BENCHMARK(BM_GemmDense)->Apply(gemm_shapes);
BENCHMARK(BM_GemmOuter)->Apply(gemm_shapes);

BENCHMARK(BM_ActorForwardEigen)->Arg(512)->Arg(4096);
BENCHMARK(BM_ActorForwardBackwardEigen)->Arg(512)->Arg(4096);
BENCHMARK(BM_CriticForwardBackwardEigen)->Arg(512)->Arg(4096);
BENCHMARK(BM_ActorForward)->Arg(512)->Arg(4096);
BENCHMARK(BM_ActorForwardBackward)->Arg(512)->Arg(4096);
BENCHMARK(BM_CriticForwardBackward)->Arg(512)->Arg(4096);

#ifdef NNFC_LEARN_HAVE_SIM
static void BM_PositionEnvStep(benchmark::State& st) {
  const auto robot = nnfc::sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/x500.yaml");
  TaskConfig task;
  const int n = static_cast<int>(st.range(0));
  PositionEnv env(robot, task, n, 1, static_cast<int>(st.range(1)));
  std::vector<float> obs(static_cast<std::size_t>(n) * kObsSize), act(static_cast<std::size_t>(n) * kActSize, 0.01f),
      rew(n);
  std::vector<std::uint8_t> done(n), tout(n);
  env.reset(1, obs.data());
  for (auto _ : st) env.step(act.data(), obs.data(), rew.data(), done.data(), tout.data());
  st.SetItemsProcessed(st.iterations() * n);  // policy steps (each = task.sim_substeps physics steps)
}
BENCHMARK(BM_PositionEnvStep)->Args({4096, 1})->Args({4096, 2});
#endif

BENCHMARK_MAIN();
