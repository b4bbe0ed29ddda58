// Multilayer perceptron with reverse-mode gradients, batched column-wise (one sample per column) so the
// work is a few float GEMMs per layer. Parameters live in one flat vector (per layer: W column-major
// out x in, then b) so optimizers and reductions are plain loops.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "learn/dense_net.h"

namespace nnfc::learn {

using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;
using Vec = Eigen::Matrix<float, Eigen::Dynamic, 1>;
using MatRef = Eigen::Ref<const Mat>;

class Mlp {
 public:
  Mlp() = default;
  // sizes = {in, hidden..., out}; `hidden` is applied after every layer but the last, `output` after the last.
  Mlp(std::vector<int> sizes, Activation hidden, Activation output);

  // PyTorch-like init: U(-1/sqrt(in), 1/sqrt(in)) for W and b; the last layer's W scaled by out_scale.
  void init(std::mt19937_64& rng, float out_scale = 1.f);

  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  const std::vector<int>& sizes() const { return sizes_; }
  Activation hidden_activation() const { return hidden_; }
  Activation output_activation() const { return output_; }
  std::size_t num_params() const { return params_.size(); }
  std::vector<float>& params() { return params_; }
  const std::vector<float>& params() const { return params_; }

  // Post-activations of every layer for one batch: a[0] is the input, a.back() the output.
  struct Cache {
    std::vector<Mat> a;
    std::vector<Mat> delta;  // scratch for backward
  };

  // X: in x B. Fills cache; returns a reference to the output (out x B).
  const Mat& forward(const MatRef& X, Cache& cache) const;
  // Output only (no cache kept beyond `cache`).
  // Accumulates d loss / d params into grad (size num_params) from dY = d loss / d output (out x B).
  // If dX is given it receives d loss / d input.
  void backward(Cache& cache, const MatRef& dY, float* grad, Mat* dX = nullptr) const;

  // Dense layers for export/evaluation (row-major weights).
  DenseNet to_dense(bool clip_output) const;

 private:
  Eigen::Map<const Mat> W(int l) const { return {params_.data() + w_off_[l], sizes_[l + 1], sizes_[l]}; }
  Eigen::Map<const Vec> b(int l) const { return {params_.data() + b_off_[l], sizes_[l + 1]}; }
  Activation act(int l) const { return l + 1 == num_layers() ? output_ : hidden_; }

  std::vector<int> sizes_{1, 1};
  Activation hidden_ = Activation::Relu, output_ = Activation::None;
  std::vector<float> params_;
  std::vector<std::size_t> w_off_, b_off_;
};

}  // namespace nnfc::learn
