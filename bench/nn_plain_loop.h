// The baseline for the nn benchmarks: the same MLP as a plain triple loop (layer, output, input) over
// weights copied out of the model, as one would write it by hand. Host-only, header-only.
#pragma once
#include <cmath>
#include <vector>

#include "nn/nn.h"

namespace nnfc::bench {

struct PlainMlp {
  struct Layer {
    int in = 0, out = 0;
    std::vector<float> w, b;  // [out][in], [out]
    float lo = -INFINITY, hi = INFINITY;
  };
  std::vector<Layer> layers;
  bool final_tanh = false;
  std::vector<float> buf_a, buf_b;

  // From a float MLP model's execution plan (FULLY_CONNECTED steps, optional final TANH); false otherwise.
  bool from_model(const nn::Model& m) {
    for (size_t k = 0; k < m.num_steps(); ++k) {
      const nn::detail::Step& s = m.step(k);
      if (s.kind == nn::detail::StepKind::kTanhF32 && k + 1 == m.num_steps()) {
        final_tanh = true;
        continue;
      }
      if (s.kind != nn::detail::StepKind::kFcF32 || s.batches != 1) return false;
      Layer l;
      l.in = s.in_dim;
      l.out = s.out_dim;
      const float* w = reinterpret_cast<const float*>(m.tensor(size_t(s.b)).data);
      l.w.assign(w, w + size_t(l.in) * size_t(l.out));
      if (s.c >= 0) {
        const float* b = reinterpret_cast<const float*>(m.tensor(size_t(s.c)).data);
        l.b.assign(b, b + l.out);
      } else {
        l.b.assign(size_t(l.out), 0.0f);
      }
      l.lo = s.lo;
      l.hi = s.hi;
      layers.push_back(std::move(l));
    }
    size_t widest = 0;
    for (const Layer& l : layers) widest = std::max(widest, size_t(std::max(l.in, l.out)));
    buf_a.assign(widest, 0.0f);
    buf_b.assign(widest, 0.0f);
    return !layers.empty();
  }

  const float* run(const float* x) {
    const float* in = x;
    float* out = buf_a.data();
    for (const Layer& l : layers) {
      for (int o = 0; o < l.out; ++o) {
        float acc = 0.0f;
        for (int i = 0; i < l.in; ++i) acc += l.w[size_t(o) * size_t(l.in) + size_t(i)] * in[i];
        acc += l.b[size_t(o)];
        out[o] = std::min(std::max(acc, l.lo), l.hi);
      }
      in = out;
      out = out == buf_a.data() ? buf_b.data() : buf_a.data();
    }
    if (final_tanh) {
      float* y = const_cast<float*>(in);
      for (int o = 0; o < layers.back().out; ++o) y[o] = std::tanh(y[o]);
    }
    return in;
  }
};

}  // namespace nnfc::bench
