// The Cortex-M7 int8 FULLY_CONNECTED (firmware/nn/kernels_m7_int8.cpp) against TFLite's reference
// arithmetic (written out below; requantization from nnfc_nn): bit-identical outputs on every shape
// up to 40 x 9 (each input-block remainder and partial row group), 1-2 batches, per-tensor and
// per-channel scales, with and without bias, random offsets, multipliers (below and above 1) and
// clamps; extreme inputs and weights (-128/127) included. Exits 0 when all agree, 1 otherwise.
#include <stdint.h>

#include "console.h"
#include "nn/kernels.h"
#include "nn/kernels_m7.h"

static_assert(NNFC_NN_KERNELS_M7, "this test is for the M7 kernel");
namespace con = nnfc::m7::console;
namespace k = nnfc::nn::kernels;

namespace {
uint32_t g_rng = 2024;
uint32_t next() {
  g_rng ^= g_rng << 13;
  g_rng ^= g_rng >> 17;
  g_rng ^= g_rng << 5;
  return g_rng;
}
int8_t rand_i8(bool extreme) {
  if (extreme) return (next() & 1) ? int8_t(127) : int8_t(-128);
  return int8_t(next() & 0xFF);
}

constexpr int kMaxIn = 40, kMaxOut = 9, kMaxBatch = 2;
int8_t g_x[kMaxBatch * kMaxIn], g_w[kMaxOut * kMaxIn], g_y[kMaxBatch * kMaxOut], g_ref[kMaxBatch * kMaxOut];
int32_t g_bias[kMaxOut], g_mult[kMaxOut];
int g_shift_int[kMaxOut];
int32_t g_shift[kMaxOut];

// The int8 FULLY_CONNECTED as TFLite's reference kernel computes it, written out here so that the
// comparison does not depend on which kernel nnfc_nn dispatches to on this target.
void reference_fc_i8(const int8_t* x, const int8_t* w, const int32_t* bias, int8_t* y, int batches, int in_dim,
                     int out_dim, const k::FcInt8Params& p) {
  for (int b = 0; b < batches; ++b)
    for (int o = 0; o < out_dim; ++o) {
      uint32_t acc = 0;  // int32 arithmetic with wrap-around
      for (int i = 0; i < in_dim; ++i) acc += uint32_t((x[b * in_dim + i] + p.input_offset) * w[o * in_dim + i]);
      if (bias) acc += uint32_t(bias[o]);
      const int c = p.per_channel ? o : 0;
      const int64_t v =
          int64_t(k::multiply_by_quantized_multiplier(int32_t(acc), p.multiplier[c], p.shift[c])) + p.output_offset;
      y[b * out_dim + o] = int8_t(v < p.act_min ? p.act_min : (v > p.act_max ? p.act_max : v));
    }
}

int run_case(int batches, int in, int out, bool with_bias, bool per_channel, bool extreme) {
  for (int i = 0; i < batches * in; ++i) g_x[i] = rand_i8(extreme);
  for (int i = 0; i < out * in; ++i) g_w[i] = extreme ? rand_i8(true) : int8_t(int(next() % 255) - 127);
  for (int o = 0; o < out; ++o) {
    g_bias[o] = int32_t(next() % 20001) - 10000;
    // mostly (1e-4, 0.9] as real models have; every 8th above 1 (positive shift: the left-shift path)
    const double real = (next() % 8 == 0) ? 1.0 + double(next() % 1000) * 1e-3 : 1e-4 + double(next() % 10000) * 0.9e-4;
    k::quantize_multiplier(real, &g_mult[o], &g_shift_int[o]);
    g_shift[o] = g_shift_int[o];
  }
  k::FcInt8Params p{};
  p.input_offset = int32_t(next() % 256) - 127;  // -zero_point, zero_point in [-128, 127]
  p.output_offset = int32_t(next() % 256) - 128;
  p.multiplier = g_mult;
  p.shift = g_shift;
  p.per_channel = per_channel;
  p.act_min = (next() & 1) ? -128 : int32_t(next() % 64) - 128;
  p.act_max = (next() & 1) ? 127 : int32_t(next() % 64) + 64;
  reference_fc_i8(g_x, g_w, with_bias ? g_bias : nullptr, g_ref, batches, in, out, p);
  k::m7::fully_connected_i8(g_x, g_w, with_bias ? g_bias : nullptr, g_y, batches, in, out, p);
  for (int i = 0; i < batches * out; ++i)
    if (g_y[i] != g_ref[i]) {
      con::write("  FAIL batches=");
      con::write_int(batches);
      con::write(" in=");
      con::write_int(in);
      con::write(" out=");
      con::write_int(out);
      con::write(" at ");
      con::write_int(i);
      con::write(": ");
      con::write_int(g_y[i]);
      con::write(" vs reference ");
      con::write_int(g_ref[i]);
      con::write("\n");
      return 1;
    }
  return 0;
}
}  // namespace

int main() {
  con::write("m7_fc_int8_kernel_test\n");
  int failures = 0, cases = 0;
  for (int batches = 1; batches <= kMaxBatch; ++batches)
    for (int in = 1; in <= kMaxIn; ++in)
      for (int out = 1; out <= kMaxOut; ++out)
        for (int variant = 0; variant < 8; ++variant) {
          failures += run_case(batches, in, out, variant & 1, variant & 2, variant & 4);
          ++cases;
        }
  con::write_int(cases);
  con::write(" cases, ");
  con::write_int(failures);
  con::write(" failed\n");
  return failures ? 1 : 0;
}
