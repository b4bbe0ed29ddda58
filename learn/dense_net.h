// A plain dense-layer network: the hand-off format from training to export and evaluation.
// Header-only and dependency-free so export/ can include it without linking nnfc_learn.
#pragma once
#include <cmath>
#include <vector>

namespace nnfc::learn {

enum class Activation { None, Relu, Tanh, Elu };

inline float activate(Activation a, float x) {
  switch (a) {
    case Activation::Relu:
      return x > 0.f ? x : 0.f;
    case Activation::Tanh:
      return std::tanh(x);
    case Activation::Elu:
      return x > 0.f ? x : std::expm1(x);
    case Activation::None:
      break;
  }
  return x;
}

struct DenseLayer {
  int in = 0, out = 0;
  std::vector<float> weight;  // row-major out x in: y = W x + b
  std::vector<float> bias;    // out
  Activation act = Activation::None;
};

struct DenseNet {
  std::vector<DenseLayer> layers;
  bool clip_output = true;  // clip the last layer's output to [-1, 1]

  int input_size() const { return layers.empty() ? 0 : layers.front().in; }
  int output_size() const { return layers.empty() ? 0 : layers.back().out; }

  // Reference evaluation of one sample (float, straightforward loops).
  std::vector<float> operator()(const std::vector<float>& x) const {
    std::vector<float> cur = x, next;
    for (const auto& l : layers) {
      next.assign(l.out, 0.f);
      for (int o = 0; o < l.out; ++o) {
        float s = l.bias[o];
        for (int i = 0; i < l.in; ++i) s += l.weight[o * l.in + i] * cur[i];
        next[o] = activate(l.act, s);
      }
      cur.swap(next);
    }
    if (clip_output)
      for (float& v : cur) v = v < -1.f ? -1.f : (v > 1.f ? 1.f : v);
    return cur;
  }
};

}  // namespace nnfc::learn
