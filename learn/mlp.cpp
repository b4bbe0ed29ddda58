#include "learn/mlp.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "learn/gemm.h"

namespace nnfc::learn {

Mlp::Mlp(std::vector<int> sizes, Activation hidden, Activation output)
    : sizes_(std::move(sizes)), hidden_(hidden), output_(output) {
  if (sizes_.size() < 2) throw std::invalid_argument("Mlp: need at least input and output sizes");
  std::size_t off = 0;
  for (std::size_t l = 0; l + 1 < sizes_.size(); ++l) {
    if (sizes_[l] <= 0 || sizes_[l + 1] <= 0)
      throw std::invalid_argument("Mlp: layer size must be positive (layer " + std::to_string(l) + ")");
    w_off_.push_back(off);
    off += static_cast<std::size_t>(sizes_[l]) * sizes_[l + 1];
    b_off_.push_back(off);
    off += sizes_[l + 1];
  }
  params_.assign(off, 0.f);
}

void Mlp::init(std::mt19937_64& rng, float out_scale) {
  for (int l = 0; l < num_layers(); ++l) {
    const float bound = 1.f / std::sqrt(static_cast<float>(sizes_[l]));
    std::uniform_real_distribution<float> u(-bound, bound);
    const float ws = (l + 1 == num_layers()) ? out_scale : 1.f;
    const std::size_t nw = static_cast<std::size_t>(sizes_[l]) * sizes_[l + 1];
    for (std::size_t i = 0; i < nw; ++i) params_[w_off_[l] + i] = ws * u(rng);
    for (int i = 0; i < sizes_[l + 1]; ++i) params_[b_off_[l] + i] = (l + 1 == num_layers()) ? 0.f : u(rng);
  }
}

static void apply_activation(Activation a, Mat& m) {
  switch (a) {
    case Activation::Relu:
      m = m.cwiseMax(0.f);
      break;
    case Activation::Tanh:
      m = m.array().tanh().matrix();
      break;
    case Activation::Elu:
      m = (m.array() > 0.f).select(m.array(), m.array().exp() - 1.f).matrix();
      break;
    case Activation::None:
      break;
  }
}

// delta *= f'(z), written in terms of the post-activation y = f(z).
static void apply_derivative(Activation a, const Mat& y, Mat& delta) {
  // Plain loops over the raw buffers: they vectorize, unlike Eigen's select().
  const float* py = y.data();
  float* pd = delta.data();
  const Eigen::Index n = delta.size();
  switch (a) {
    case Activation::Relu:
      for (Eigen::Index i = 0; i < n; ++i) pd[i] = py[i] > 0.f ? pd[i] : 0.f;
      break;
    case Activation::Tanh:
      for (Eigen::Index i = 0; i < n; ++i) pd[i] *= 1.f - py[i] * py[i];
      break;
    case Activation::Elu:
      for (Eigen::Index i = 0; i < n; ++i) pd[i] = py[i] > 0.f ? pd[i] : pd[i] * (py[i] + 1.f);
      break;
    case Activation::None:
      break;
  }
}

const Mat& Mlp::forward(const MatRef& X, Cache& cache) const {
  if (X.rows() != input_size())
    throw std::invalid_argument("Mlp::forward: input has " + std::to_string(X.rows()) + " rows, expected " +
                                std::to_string(input_size()));
  const int L = num_layers();
  cache.a.resize(L + 1);
  cache.a[0] = X;
  for (int l = 0; l < L; ++l) {
    Mat& y = cache.a[l + 1];
    const int m = sizes_[l + 1], k = sizes_[l], n = static_cast<int>(X.cols());
    y.resize(m, n);
    // Bias and ReLU are fused into the kernel; other activations are a separate pass.
    const bool relu = act(l) == Activation::Relu;
    gemm::dense(params_.data() + w_off_[l], m, false, m, k, cache.a[l].data(), k, n, params_.data() + b_off_[l], relu,
                y.data(), m);
    if (!relu) apply_activation(act(l), y);
  }
  return cache.a[L];
}

void Mlp::backward(Cache& cache, const MatRef& dY, float* grad, Mat* dX) const {
  const int L = num_layers();
  cache.delta.resize(2);
  Mat* cur = &cache.delta[0];
  Mat* prev = &cache.delta[1];
  *cur = dY;
  apply_derivative(act(L - 1), cache.a[L], *cur);
  for (int l = L - 1; l >= 0; --l) {
    // Here *cur = d loss / d (pre-activation of layer l).
    const int m = sizes_[l + 1], k = sizes_[l], n = static_cast<int>(cur->cols());
    gemm::row_sums(cur->data(), m, m, n, grad + b_off_[l]);
    gemm::accumulate_outer(cur->data(), m, cache.a[l].data(), k, m, k, n, grad + w_off_[l], m);
    if (l > 0 || dX) {
      // d loss / d a[l] = W^T cur; below the input it also goes through layer l-1's activation, which for
      // ReLU the kernel applies as it stores (gate = a[l]).
      const bool below = l > 0;
      const bool fuse_relu = below && act(l - 1) == Activation::Relu;
      prev->resize(k, n);
      gemm::dense(params_.data() + w_off_[l], m, true, k, m, cur->data(), m, n, nullptr, false, prev->data(), k,
                  fuse_relu ? cache.a[l].data() : nullptr);
      std::swap(cur, prev);
      if (below && !fuse_relu) apply_derivative(act(l - 1), cache.a[l], *cur);
    }
  }
  if (dX) *dX = *cur;
}

DenseNet Mlp::to_dense(bool clip_output) const {
  DenseNet net;
  net.clip_output = clip_output;
  for (int l = 0; l < num_layers(); ++l) {
    DenseLayer d;
    d.in = sizes_[l];
    d.out = sizes_[l + 1];
    d.act = act(l);
    d.weight.resize(static_cast<std::size_t>(d.in) * d.out);
    const auto w = W(l);
    for (int o = 0; o < d.out; ++o)
      for (int i = 0; i < d.in; ++i) d.weight[static_cast<std::size_t>(o) * d.in + i] = w(o, i);
    d.bias.assign(b(l).data(), b(l).data() + d.out);
    net.layers.push_back(std::move(d));
  }
  return net;
}

}  // namespace nnfc::learn
