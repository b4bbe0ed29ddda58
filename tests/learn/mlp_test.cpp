// Gradients of the MLP against central finite differences, Adam on a quadratic, deterministic pool.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "learn/adam.h"
#include "learn/mlp.h"
#include "learn/thread_pool.h"

using namespace nnfc::learn;

namespace {

// loss = sum(C .* net(X)), evaluated in double from the float forward pass.
double loss(const Mlp& net, const Mat& X, const Mat& C) {
  Mlp::Cache cache;
  const Mat& y = net.forward(X, cache);
  return (y.cast<double>().array() * C.cast<double>().array()).sum();
}

void check_gradients(std::vector<int> sizes, Activation hidden, Activation out, int batch) {
  std::mt19937_64 rng(7);
  Mlp net(sizes, hidden, out);
  net.init(rng, 1.f);
  std::normal_distribution<float> n(0.f, 1.f);
  Mat X(sizes.front(), batch), C(sizes.back(), batch);
  for (int i = 0; i < X.size(); ++i) X.data()[i] = n(rng);
  for (int i = 0; i < C.size(); ++i) C.data()[i] = n(rng);

  Mlp::Cache cache;
  net.forward(X, cache);
  std::vector<float> grad(net.num_params(), 0.f);
  Mat dX;
  net.backward(cache, C, grad.data(), &dX);

  const float eps = 1e-3f;
  int checked = 0;
  for (std::size_t i = 0; i < net.num_params(); ++i) {
    Mlp p = net, m = net;
    p.params()[i] += eps;
    m.params()[i] -= eps;
    const double fd = (loss(p, X, C) - loss(m, X, C)) / (2.0 * eps);
    EXPECT_NEAR(grad[i], fd, 2e-3 + 2e-2 * std::abs(fd)) << "param " << i;
    ++checked;
  }
  for (int i = 0; i < X.size(); ++i) {
    Mat xp = X, xm = X;
    xp.data()[i] += eps;
    xm.data()[i] -= eps;
    const double fd = (loss(net, xp, C) - loss(net, xm, C)) / (2.0 * eps);
    EXPECT_NEAR(dX.data()[i], fd, 2e-3 + 2e-2 * std::abs(fd)) << "input " << i;
  }
  EXPECT_EQ(checked, static_cast<int>(net.num_params()));
}

}  // namespace

TEST(Mlp, GradientsReluMatchFiniteDifferences) { check_gradients({5, 7, 6, 3}, Activation::Relu, Activation::None, 4); }
TEST(Mlp, GradientsTanhMatchFiniteDifferences) { check_gradients({4, 8, 2}, Activation::Tanh, Activation::Tanh, 5); }
TEST(Mlp, GradientsEluMatchFiniteDifferences) {
  check_gradients({3, 6, 5, 4, 2}, Activation::Elu, Activation::None, 3);
}
TEST(Mlp, GradientsSingleLayer) { check_gradients({6, 2}, Activation::Relu, Activation::None, 3); }
// Narrow outputs after wide layers (like the critic's value head) take the GEMM's dot-product path.
TEST(Mlp, GradientsNarrowOutputAfterWideLayer) {
  check_gradients({9, 40, 1}, Activation::Relu, Activation::None, 5);
  check_gradients({6, 33, 2}, Activation::Tanh, Activation::None, 4);
}

TEST(Mlp, GradientAccumulatesOverBatchSplits) {
  // Backward over two halves of a batch sums to backward over the whole batch (the parallel split).
  std::mt19937_64 rng(3);
  Mlp net({15, 64, 32, 4}, Activation::Relu, Activation::None);
  net.init(rng);
  Mat X = Mat::Random(15, 10), C = Mat::Random(4, 10);
  Mlp::Cache c;
  std::vector<float> whole(net.num_params(), 0.f), parts(net.num_params(), 0.f);
  net.forward(X, c);
  net.backward(c, C, whole.data());
  net.forward(X.leftCols(6), c);
  net.backward(c, C.leftCols(6), parts.data());
  net.forward(X.rightCols(4), c);
  net.backward(c, C.rightCols(4), parts.data());
  for (std::size_t i = 0; i < whole.size(); ++i) EXPECT_NEAR(whole[i], parts[i], 1e-4f);
}

TEST(Mlp, DenseNetMatchesForward) {
  std::mt19937_64 rng(5);
  Mlp net({15, 64, 32, 4}, Activation::Relu, Activation::None);
  net.init(rng, 3.f);
  DenseNet d = net.to_dense(false);
  ASSERT_EQ(d.layers.size(), 3u);
  EXPECT_EQ(d.layers[0].in, 15);
  EXPECT_EQ(d.layers[2].out, 4);
  Mat X = Mat::Random(15, 3);
  Mlp::Cache c;
  const Mat& y = net.forward(X, c);
  for (int s = 0; s < 3; ++s) {
    std::vector<float> x(X.col(s).data(), X.col(s).data() + 15);
    auto out = d(x);
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(out[j], y(j, s), 1e-5f);
  }
}

TEST(Mlp, RejectsWrongInputSize) {
  Mlp net({3, 4, 2}, Activation::Relu, Activation::None);
  Mlp::Cache c;
  EXPECT_THROW(net.forward(Mat::Zero(4, 2), c), std::invalid_argument);
  EXPECT_THROW(Mlp({3, 0, 2}, Activation::Relu, Activation::None), std::invalid_argument);
}

TEST(Adam, MinimizesQuadratic) {
  // f(p) = sum (p_i - t_i)^2, gradient 2 (p - t).
  std::vector<float> p{5.f, -3.f, 0.5f}, t{1.f, 2.f, -1.f}, g(3);
  Adam opt(3);
  for (int it = 0; it < 2000; ++it) {
    for (int i = 0; i < 3; ++i) g[i] = 2.f * (p[i] - t[i]);
    opt.step(p, g, 0.05f);
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], t[i], 1e-2f);
}

TEST(Adam, FirstStepHasLearningRateSize) {
  // Bias correction makes the first update lr * sign(g) (PyTorch's behaviour).
  std::vector<float> p{0.f, 0.f}, g{0.3f, -40.f};
  Adam opt(2);
  opt.step(p, g, 0.01f);
  EXPECT_NEAR(p[0], -0.01f, 1e-6f);
  EXPECT_NEAR(p[1], 0.01f, 1e-6f);
}

TEST(ClipGradNorm, ScalesToMaxNorm) {
  std::vector<float> g{3.f, 4.f};
  EXPECT_NEAR(clip_grad_norm(g, 1.f), 5.f, 1e-6f);
  EXPECT_NEAR(g[0], 0.6f, 1e-5f);
  EXPECT_NEAR(g[1], 0.8f, 1e-5f);
}

TEST(ThreadPool, RunsEveryPartOnceWithFixedRanges) {
  ThreadPool pool(2);
  for (int rep = 0; rep < 200; ++rep) {
    std::vector<int> hits(7, 0);
    pool.run(7, [&](int p) { hits[p] += 1; });
    for (int h : hits) ASSERT_EQ(h, 1);
  }
  std::vector<int> owner(101, -1);
  pool.for_range(101, [&](int p, int b, int e) {
    for (int i = b; i < e; ++i) owner[i] = p;
  });
  for (int i = 0; i < 101; ++i) EXPECT_EQ(owner[i], i < 50 ? 0 : 1) << i;
}
