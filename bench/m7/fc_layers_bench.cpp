// Instruction counts (bench/m7/insn_count.h) of the X500 policy's layer shapes, 15-64-32-4 with
// ReLU, ReLU, none, with random weights: the M7 kernel against a plain triple loop compiled by GCC.
// Regions: 0 empty pair, 1 M7 kernel (three layers), 2 plain loop (three layers); the same shapes in
// int8 (random weights, per-channel scales): 3 TFLite's reference loop, 4 the M7 int8 kernel.
#include <stdint.h>

#include "bench.h"
#include "console.h"
#include "nn/kernels.h"
#include "nn/kernels_m7.h"

namespace {
constexpr int kIn = 15, kH1 = 64, kH2 = 32, kOut = 4;
float g_w1[kH1 * kIn], g_b1[kH1], g_w2[kH2 * kH1], g_b2[kH2], g_w3[kOut * kH2], g_b3[kOut];
float g_x[kIn], g_h1[kH1], g_h2[kH2], g_y[kOut], g_y_plain[kOut];

uint32_t g_rng = 99;
float uniform() {
  g_rng = g_rng * 1664525u + 1013904223u;
  return static_cast<float>(g_rng >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

int8_t g_q_w1[kH1 * kIn], g_q_w2[kH2 * kH1], g_q_w3[kOut * kH2], g_q_x[kIn], g_q_h1[kH1], g_q_h2[kH2];
int8_t g_q_y[kOut], g_q_y_m7[kOut];
int32_t g_q_b1[kH1], g_q_b2[kH2], g_q_b3[kOut], g_mult[kH1], g_shift[kH1];

// TFLite's reference int8 FULLY_CONNECTED, plainly (nnfc_nn forwards to the M7 kernel on this target).
__attribute__((noinline)) void plain_fc_i8(const int8_t* x, const int8_t* w, const int32_t* bias, int8_t* y, int in,
                                           int out, const nnfc::nn::kernels::FcInt8Params& p) {
  for (int o = 0; o < out; ++o) {
    int32_t acc = 0;
    for (int i = 0; i < in; ++i) acc += (x[i] + p.input_offset) * w[o * in + i];
    acc += bias[o];
    const int c = p.per_channel ? o : 0;
    const int32_t v =
        nnfc::nn::kernels::multiply_by_quantized_multiplier(acc, p.multiplier[c], p.shift[c]) + p.output_offset;
    y[o] = int8_t(v < p.act_min ? p.act_min : (v > p.act_max ? p.act_max : v));
  }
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

  // int8: per-channel multipliers ~ 0.004, zero points as a real converter would give.
  for (int8_t& v : g_q_w1) v = static_cast<int8_t>(uniform() * 127);
  for (int8_t& v : g_q_w2) v = static_cast<int8_t>(uniform() * 127);
  for (int8_t& v : g_q_w3) v = static_cast<int8_t>(uniform() * 127);
  for (int8_t& v : g_q_x) v = static_cast<int8_t>(uniform() * 127);
  for (int32_t& v : g_q_b1) v = static_cast<int32_t>(uniform() * 2000);
  for (int32_t& v : g_q_b2) v = static_cast<int32_t>(uniform() * 2000);
  for (int32_t& v : g_q_b3) v = static_cast<int32_t>(uniform() * 2000);
  for (int o = 0; o < kH1; ++o) {
    int shift;
    k::quantize_multiplier(0.003 + 0.002 * (o % 7) / 7.0, &g_mult[o], &shift);
    g_shift[o] = shift;
  }
  k::FcInt8Params relu{5, -128, g_mult, g_shift, true, -128, 127}, none{128, 3, g_mult, g_shift, true, -128, 127};
  bench_begin();
  plain_fc_i8(g_q_x, g_q_w1, g_q_b1, g_q_h1, kIn, kH1, relu);
  plain_fc_i8(g_q_h1, g_q_w2, g_q_b2, g_q_h2, kH1, kH2, relu);
  plain_fc_i8(g_q_h2, g_q_w3, g_q_b3, g_q_y, kH2, kOut, none);
  bench_end();
  bench_begin();
  k::m7::fully_connected_i8(g_q_x, g_q_w1, g_q_b1, g_q_h1, 1, kIn, kH1, relu);
  k::m7::fully_connected_i8(g_q_h1, g_q_w2, g_q_b2, g_q_h2, 1, kH1, kH2, relu);
  k::m7::fully_connected_i8(g_q_h2, g_q_w3, g_q_b3, g_q_y_m7, 1, kH2, kOut, none);
  bench_end();
  for (int i = 0; i < kOut; ++i)
    if (g_q_y[i] != g_q_y_m7[i]) {
      nnfc::m7::console::write("fc_layers_bench: int8 M7 kernel differs from the reference loop\n");
      return 1;
    }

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
