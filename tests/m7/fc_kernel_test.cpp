// The Cortex-M7 FULLY_CONNECTED kernel (firmware/nn/kernels_m7.cpp) against a plain double-precision
// reference on many shapes (every chunk remainder, partial row groups, batches), with and without bias,
// for each clamp; and no write outside the output. Exits 0 when all agree, 1 otherwise.
#include <math.h>
#include <stdint.h>

#include "console.h"
#include "nn/kernels.h"
#include "nn/kernels_m7.h"

static_assert(NNFC_NN_KERNELS_M7, "this test is for the M7 kernel");
namespace con = nnfc::m7::console;

namespace {
uint32_t g_rng = 12345;
float uniform() {  // xorshift32 -> [-1, 1)
  g_rng ^= g_rng << 13;
  g_rng ^= g_rng >> 17;
  g_rng ^= g_rng << 5;
  return static_cast<float>(g_rng >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

constexpr int kMaxIn = 40, kMaxOut = 11, kMaxBatch = 2, kGuard = 4;
float g_x[kMaxBatch * kMaxIn], g_w[kMaxOut * kMaxIn], g_b[kMaxOut];
float g_y[kMaxBatch * kMaxOut + 2 * kGuard];
constexpr float kSentinel = 12345.0f;

int run_case(int batches, int in, int out, bool with_bias, float lo, float hi) {
  for (int i = 0; i < batches * in; ++i) g_x[i] = uniform();
  for (int i = 0; i < out * in; ++i) g_w[i] = uniform();
  for (int i = 0; i < out; ++i) g_b[i] = uniform();
  for (float& v : g_y) v = kSentinel;
  float* y = g_y + kGuard;
  nnfc::nn::kernels::fully_connected_f32(g_x, g_w, with_bias ? g_b : nullptr, y, batches, in, out, lo, hi);
  int bad = 0;
  for (int i = 0; i < kGuard; ++i) bad += g_y[i] != kSentinel;
  for (int i = kGuard + batches * out; i < kMaxBatch * kMaxOut + 2 * kGuard; ++i) bad += g_y[i] != kSentinel;
  for (int b = 0; b < batches; ++b)
    for (int o = 0; o < out; ++o) {
      double acc = with_bias ? g_b[o] : 0.0;
      for (int i = 0; i < in; ++i) acc += static_cast<double>(g_x[b * in + i]) * g_w[o * in + i];
      acc = acc < lo ? lo : acc > hi ? hi : acc;
      // float accumulation of `in` terms of magnitude <= 1: a few ulps of the running sum
      if (fabs(acc - y[b * out + o]) > 1e-6 * (in + 1)) ++bad;
    }
  if (bad) {
    con::write("  FAIL batches=");
    con::write_int(batches);
    con::write(" in=");
    con::write_int(in);
    con::write(" out=");
    con::write_int(out);
    con::write(with_bias ? " bias" : " no-bias");
    con::write(" lo=");
    con::write_float(lo, 3);
    con::write(" hi=");
    con::write_float(hi, 3);
    con::write("\n");
  }
  return bad ? 1 : 0;
}
}  // namespace

int main() {
  con::write("m7_fc_kernel_test\n");
  const float clamps[][2] = {{-INFINITY, INFINITY}, {0.0f, INFINITY}, {0.0f, 6.0f}, {-1.0f, 1.0f}, {-INFINITY, 0.25f}};
  int failures = 0, cases = 0;
  for (int batches = 1; batches <= kMaxBatch; ++batches)
    for (int in = 1; in <= kMaxIn; ++in)
      for (int out = 1; out <= kMaxOut; ++out)
        for (int bias = 0; bias < 2; ++bias)
          for (const auto& c : clamps) {
            failures += run_case(batches, in, out, bias != 0, c[0], c[1]);
            ++cases;
          }
  con::write_int(cases);
  con::write(" cases, ");
  con::write_int(failures);
  con::write(" failed\n");
  return failures ? 1 : 0;
}
