// int8 FULLY_CONNECTED for the Cortex-M7 (Armv7E-M DSP extension), selected by kernels_m7.h.
//
// acc[o] = sum_i (x[i] + input_offset) * w[o][i]: the offset input is packed once per batch as 16-bit
// pairs (x0', x2') and (x1', x3') per 4 inputs; each row's 4 weights are one 32-bit load split by
// SXTB16 into (w0, w2) and (w1, w3); two SMLADs then do the 4 multiply-accumulates. Four rows share
// each input block. int32 wrap-around as the portable kernel's; the requantization is the same code.
#include "nn/kernels_m7.h"

#if NNFC_NN_KERNELS_M7
#include <arm_acle.h>
#include <string.h>

namespace nnfc::nn::kernels::m7 {
namespace {
constexpr int kMaxPackedInputs = 512;  // larger layers use the portable kernel

inline uint32_t load32(const int8_t* p) {  // unaligned word load (allowed on the M7 for LDR)
  uint32_t v;
  memcpy(&v, p, 4);
  return v;
}

inline int32_t sxtb16_ror8(uint32_t v) {  // bytes 1 and 3 sign-extended: one SXTB16 with ROR #8
  int32_t r;
  asm("sxtb16 %0, %1, ror #8" : "=r"(r) : "r"(v));
  return r;
}

inline int8_t requantize(int32_t acc, const int32_t* bias, int o, const FcInt8Params& p) {
  if (bias) acc = int32_t(uint32_t(acc) + uint32_t(bias[o]));
  const int c = p.per_channel ? o : 0;
  const int64_t v = int64_t(multiply_by_quantized_multiplier(acc, p.multiplier[c], p.shift[c])) + p.output_offset;
  return int8_t(v < p.act_min ? p.act_min : (v > p.act_max ? p.act_max : v));
}
}  // namespace

void fully_connected_i8(const int8_t* x, const int8_t* w, const int32_t* bias, int8_t* y, int batches, int in_dim,
                        int out_dim, const FcInt8Params& p) {
  if (in_dim > kMaxPackedInputs) {
    kernels::fully_connected_i8(x, w, bias, y, batches, in_dim, out_dim, p);
    return;
  }
  const int blocks = in_dim / 4, tail = in_dim % 4;
  uint32_t even[kMaxPackedInputs / 4], odd[kMaxPackedInputs / 4];
  for (int b = 0; b < batches; ++b, x += in_dim, y += out_dim) {
    for (int k = 0; k < blocks; ++k) {
      const int32_t x0 = x[4 * k] + p.input_offset, x1 = x[4 * k + 1] + p.input_offset;
      const int32_t x2 = x[4 * k + 2] + p.input_offset, x3 = x[4 * k + 3] + p.input_offset;
      even[k] = (uint32_t(x0) & 0xFFFFu) | (uint32_t(x2) << 16);
      odd[k] = (uint32_t(x1) & 0xFFFFu) | (uint32_t(x3) << 16);
    }
    int o = 0;
    for (; o + 4 <= out_dim; o += 4) {
      const int8_t* w0 = w + o * in_dim;
      const int8_t* w1 = w0 + in_dim;
      const int8_t* w2 = w1 + in_dim;
      const int8_t* w3 = w2 + in_dim;
      int32_t a0 = 0, a1 = 0, a2 = 0, a3 = 0;
      for (int k = 0; k < blocks; ++k) {
        const int32_t e = int32_t(even[k]), d = int32_t(odd[k]);
        uint32_t v = load32(w0 + 4 * k);
        a0 = __smlad(e, int32_t(__sxtb16(v)), a0);
        a0 = __smlad(d, sxtb16_ror8(v), a0);
        v = load32(w1 + 4 * k);
        a1 = __smlad(e, int32_t(__sxtb16(v)), a1);
        a1 = __smlad(d, sxtb16_ror8(v), a1);
        v = load32(w2 + 4 * k);
        a2 = __smlad(e, int32_t(__sxtb16(v)), a2);
        a2 = __smlad(d, sxtb16_ror8(v), a2);
        v = load32(w3 + 4 * k);
        a3 = __smlad(e, int32_t(__sxtb16(v)), a3);
        a3 = __smlad(d, sxtb16_ror8(v), a3);
      }
      for (int i = in_dim - tail; i < in_dim; ++i) {
        const int32_t xi = x[i] + p.input_offset;
        a0 = int32_t(uint32_t(a0) + uint32_t(xi * w0[i]));
        a1 = int32_t(uint32_t(a1) + uint32_t(xi * w1[i]));
        a2 = int32_t(uint32_t(a2) + uint32_t(xi * w2[i]));
        a3 = int32_t(uint32_t(a3) + uint32_t(xi * w3[i]));
      }
      y[o] = requantize(a0, bias, o, p);
      y[o + 1] = requantize(a1, bias, o + 1, p);
      y[o + 2] = requantize(a2, bias, o + 2, p);
      y[o + 3] = requantize(a3, bias, o + 3, p);
    }
    for (; o < out_dim; ++o) {  // the last 1..3 rows
      const int8_t* wr = w + o * in_dim;
      int32_t a = 0;
      for (int k = 0; k < blocks; ++k) {
        const uint32_t v = load32(wr + 4 * k);
        a = __smlad(int32_t(even[k]), int32_t(__sxtb16(v)), a);
        a = __smlad(int32_t(odd[k]), sxtb16_ror8(v), a);
      }
      for (int i = in_dim - tail; i < in_dim; ++i) a = int32_t(uint32_t(a) + uint32_t((x[i] + p.input_offset) * wr[i]));
      y[o] = requantize(a, bias, o, p);
    }
  }
}

}  // namespace nnfc::nn::kernels::m7
#endif  // NNFC_NN_KERNELS_M7
