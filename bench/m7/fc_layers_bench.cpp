// Instruction counts (../shared/tools/m7count) of the X500 policy's layer shapes, 15-64-32-4 with
// ReLU, ReLU, none, with random weights: the M7 kernel against a plain triple loop compiled by GCC.
// Regions: 0 empty pair, 1 M7 kernel (three layers), 2 plain loop (three layers).
#include <stdint.h>

#include "bench.h"
#include "console.h"
#include "nn/kernels.h"

namespace {
constexpr int kIn = 15, kH1 = 64, kH2 = 32, kOut = 4;
float g_w1[kH1 * kIn], g_b1[kH1], g_w2[kH2 * kH1], g_b2[kH2], g_w3[kOut * kH2], g_b3[kOut];
float g_x[kIn], g_h1[kH1], g_h2[kH2], g_y[kOut], g_y_plain[kOut];

uint32_t g_rng = 99;
float uniform() {
  g_rng = g_rng * 1664525u + 1013904223u;
  return static_cast<float>(g_rng >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

__attribute__((noinline)) void plain_fc(const float* x, const float* w, const float* b, float* y, int in, int out,
                                        bool relu) {
  for (int o = 0; o < out; ++o) {
    float acc = 0;
    for (int i = 0; i < in; ++i) acc += x[i] * w[o * in + i];
    acc += b[o];
    y[o] = relu && acc < 0 ? 0 : acc;
  }
}
}  // namespace

int main() {
  namespace k = nnfc::nn::kernels;
  for (float& v : g_w1) v = uniform() * 0.3f;
  for (float& v : g_b1) v = uniform() * 0.1f;
  for (float& v : g_w2) v = uniform() * 0.2f;
  for (float& v : g_b2) v = uniform() * 0.1f;
  for (float& v : g_w3) v = uniform() * 0.2f;
  for (float& v : g_b3) v = uniform() * 0.1f;
  for (float& v : g_x) v = uniform();
  constexpr float kInf = __builtin_inff();

  bench_begin();
  bench_end();

  bench_begin();
  k::fully_connected_f32(g_x, g_w1, g_b1, g_h1, 1, kIn, kH1, 0.0f, kInf);
  k::fully_connected_f32(g_h1, g_w2, g_b2, g_h2, 1, kH1, kH2, 0.0f, kInf);
  k::fully_connected_f32(g_h2, g_w3, g_b3, g_y, 1, kH2, kOut, -kInf, kInf);
  bench_end();

  bench_begin();
  plain_fc(g_x, g_w1, g_b1, g_h1, kIn, kH1, true);
  plain_fc(g_h1, g_w2, g_b2, g_h2, kH1, kH2, true);
  plain_fc(g_h2, g_w3, g_b3, g_y_plain, kH2, kOut, false);
  bench_end();

  float worst = 0;
  for (int i = 0; i < kOut; ++i) {
    float d = g_y[i] - g_y_plain[i];
    d = d < 0 ? -d : d;
    worst = d > worst ? d : worst;
  }
  nnfc::m7::console::write("fc_layers_bench: max |m7 - plain| = ");
  nnfc::m7::console::write_float(worst, 3);
  nnfc::m7::console::write("\n");
  return worst < 1e-5f ? 0 : 1;
}
