// FULLY_CONNECTED float32 for the Cortex-M7 (FPv5-D16), selected by kernels_m7.h.
//
// Four output rows at a time: their accumulators live in s0-s3 (started from the bias), the input is
// read in chunks of up to 8 floats into s8-s15 with one VLDM, each row's weights for that chunk with one
// VLDM into s16-s23 / s24-s31, then one VFMA per multiply-accumulate. Per 32 MACs that is 5 loads and 32
// FMAs; the clamp is VMAXNM/VMINNM, the four results leave with one VSTM. Weights are read in place,
// row-major [out][in] as TFLite stores them. The sum order differs from the portable kernel (bias first,
// fused multiply-add), so results agree to float rounding, not bit for bit. Layers whose results are
// quantized later do not come here (model_steps.cpp: fully_connected_f32_reference).
#include "nn/kernels_m7.h"

#if NNFC_NN_KERNELS_M7
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "nn/kernels.h"

// One input chunk of N floats against four weight rows: x into s8.., rows 0/1 into s16.. and s24..,
// then rows 2/3 into the same registers; the FMAs of two rows interleave so that neighbours do not
// depend on each other. Accumulators: s0-s3.
#define NNFC_M7_F(x, w0, w1, a, b) "vfma.f32 " a ", s" #x ", s" #w0 "\n\tvfma.f32 " b ", s" #x ", s" #w1 "\n\t"
#define NNFC_M7_FMA_1(a, b) NNFC_M7_F(8, 16, 24, a, b)
#define NNFC_M7_FMA_2(a, b) NNFC_M7_FMA_1(a, b) NNFC_M7_F(9, 17, 25, a, b)
#define NNFC_M7_FMA_3(a, b) NNFC_M7_FMA_2(a, b) NNFC_M7_F(10, 18, 26, a, b)
#define NNFC_M7_FMA_4(a, b) NNFC_M7_FMA_3(a, b) NNFC_M7_F(11, 19, 27, a, b)
#define NNFC_M7_FMA_5(a, b) NNFC_M7_FMA_4(a, b) NNFC_M7_F(12, 20, 28, a, b)
#define NNFC_M7_FMA_6(a, b) NNFC_M7_FMA_5(a, b) NNFC_M7_F(13, 21, 29, a, b)
#define NNFC_M7_FMA_7(a, b) NNFC_M7_FMA_6(a, b) NNFC_M7_F(14, 22, 30, a, b)
#define NNFC_M7_FMA_8(a, b) NNFC_M7_FMA_7(a, b) NNFC_M7_F(15, 23, 31, a, b)
#define NNFC_M7_REGS_1 "{s8}", "{s16}", "{s24}"
#define NNFC_M7_REGS_2 "{s8-s9}", "{s16-s17}", "{s24-s25}"
#define NNFC_M7_REGS_3 "{s8-s10}", "{s16-s18}", "{s24-s26}"
#define NNFC_M7_REGS_4 "{s8-s11}", "{s16-s19}", "{s24-s27}"
#define NNFC_M7_REGS_5 "{s8-s12}", "{s16-s20}", "{s24-s28}"
#define NNFC_M7_REGS_6 "{s8-s13}", "{s16-s21}", "{s24-s29}"
#define NNFC_M7_REGS_7 "{s8-s14}", "{s16-s22}", "{s24-s30}"
#define NNFC_M7_REGS_8 "{s8-s15}", "{s16-s23}", "{s24-s31}"
#define NNFC_M7_CHUNK_TEXT(xr, w0r, w1r, fma01, fma23)                                                        \
  "vldmia %[xp]!, " xr "\n\tvldmia %[w0]!, " w0r "\n\tvldmia %[w1]!, " w1r "\n\t" fma01 "vldmia %[w2]!, " w0r \
  "\n\tvldmia %[w3]!, " w1r "\n\t" fma23
#define NNFC_M7_CHUNK_TEXT_N(regs, fma01, fma23) NNFC_M7_CHUNK_TEXT(regs, fma01, fma23)
#define NNFC_M7_CHUNK(n) \
  NNFC_M7_CHUNK_TEXT_N(NNFC_M7_REGS_##n, NNFC_M7_FMA_##n("s0", "s1"), NNFC_M7_FMA_##n("s2", "s3"))
#define NNFC_M7_REST(n) "1" #n ":\n\t" NNFC_M7_CHUNK(n) "b 9f\n\t"

// Clamp of the four accumulators with lo in s4 and hi in s5.
#define NNFC_M7_CLAMP_LOW \
  "vmaxnm.f32 s0, s0, s4\n\tvmaxnm.f32 s1, s1, s4\n\tvmaxnm.f32 s2, s2, s4\n\tvmaxnm.f32 s3, s3, s4\n\t"
#define NNFC_M7_CLAMP_HIGH \
  "vminnm.f32 s0, s0, s5\n\tvminnm.f32 s1, s1, s5\n\tvminnm.f32 s2, s2, s5\n\tvminnm.f32 s3, s3, s5\n\t"

// `groups` groups of four consecutive rows from w (row stride `row_bytes`, a multiple of 4 >= 4):
// per group the bias (4 floats, advancing) starts the accumulators, the input goes through in chunks
// of 8 (a loop) and then the rest of 0..7 (a TBH jump to the chunk of that size), the clamp, and one
// VSTM of the four results. row_bytes / 32 is the count of 8-chunks, (row_bytes / 4) % 8 the rest.
#define NNFC_M7_GROUPS_ASM(CLAMP) \
  asm volatile(                                                                                   \
      "vldmia %[cnt], {s4-s5}\n\t"                                                                \
      "8:\n\t"                                                                                    \
      "vldmia %[b]!, {s0-s3}\n\t"                                                                 \
      "add %[w1], %[w0], %[row]\n\t"                                                              \
      "add %[w2], %[w1], %[row]\n\t"                                                              \
      "add %[w3], %[w2], %[row]\n\t"                                                              \
      "mov %[xp], %[x]\n\t"                                                                       \
      "lsrs %[cnt], %[row], #5\n\t"                                                               \
      "beq 2f\n\t"                                                                                \
      "1:\n\t" NNFC_M7_CHUNK(8) "subs %[cnt], %[cnt], #1\n\t"                                     \
      "bne 1b\n\t"                                                                                \
      "2:\n\t"                                                                                    \
      "ubfx %[cnt], %[row], #2, #3\n\t"                                                           \
      "tbh [pc, %[cnt], lsl #1]\n\t"                                                              \
      "0:\n\t"                                                                                    \
      ".hword (9f-0b)/2, (11f-0b)/2, (12f-0b)/2, (13f-0b)/2\n\t"                                  \
      ".hword (14f-0b)/2, (15f-0b)/2, (16f-0b)/2, (17f-0b)/2\n\t"                                 \
      NNFC_M7_REST(1) NNFC_M7_REST(2) NNFC_M7_REST(3) NNFC_M7_REST(4)                             \
      NNFC_M7_REST(5) NNFC_M7_REST(6) NNFC_M7_REST(7)                                             \
      "9:\n\t" CLAMP                                                                              \
      "vstmia %[y]!, {s0-s3}\n\t"                                                                 \
      "mov %[w0], %[w3]\n\t"                                                                      \
      "subs %[groups], %[groups], #1\n\t"                                                         \
      "bne 8b\n\t"                                                                                \
      : [w0] "+r"(w), [b] "+r"(bias), [y] "+r"(y), [groups] "+r"(groups), [cnt] "+r"(lohi),       \
        [xp] "=&r"(xp), [w1] "=&r"(w1), [w2] "=&r"(w2), [w3] "=&r"(w3)                             \
      : [x] "r"(x), [row] "r"(row_bytes)                                                          \
      : "cc", "memory", "s0", "s1", "s2", "s3", "s4", "s5", "s8", "s9", "s10", "s11", "s12",     \
        "s13", "s14", "s15", "s16", "s17", "s18", "s19", "s20", "s21", "s22", "s23", "s24",       \
        "s25", "s26", "s27", "s28", "s29", "s30", "s31")

namespace nnfc::nn::kernels {
namespace {

// Two copies of the loop: ReLU's (the policies' hidden layers) and any other clamp. No clamp at all goes
// through the second with (-inf, inf): 8 instructions more per group of four rows (the X500 policy's
// inference +3 in all, its dispatch shorter) and 870 B less flash than a third copy. (A NaN sum then comes
// out -inf: the module's output check takes both as non-finite.)
enum class Clamp { kLow, kBoth };

template <Clamp C>
__attribute__((noinline)) void row_groups(const float* x, const float* w, const float* bias, float* y, int groups,
                                          uint32_t row_bytes, const float* lohi) {
  const float *xp, *w1, *w2, *w3;
  if constexpr (C == Clamp::kLow)
    NNFC_M7_GROUPS_ASM(NNFC_M7_CLAMP_LOW);
  else
    NNFC_M7_GROUPS_ASM(NNFC_M7_CLAMP_LOW NNFC_M7_CLAMP_HIGH);
}

// Zeros standing in for an absent bias, for up to kZeroRows rows per call of row_groups.
constexpr int kZeroRows = 64;
const float kZeroBias[kZeroRows] = {};

}  // namespace

namespace {
using RowGroups = void (*)(const float*, const float*, const float*, float*, int, uint32_t, const float*);

// Batches, an absent bias, or 1..3 rows beyond the last group of four.
__attribute__((noinline)) void fc_general(RowGroups groups, const float* x, const float* w, const float* bias, float* y,
                                          int batches, int in_dim, int out_dim, const float* lohi) {
  const uint32_t row_bytes = static_cast<uint32_t>(in_dim) * 4u;
  const int full = out_dim & ~3;
  for (int b = 0; b < batches; ++b, x += in_dim, y += out_dim) {
    for (int o = 0; o < full; o += kZeroRows) {
      const int n = full - o < kZeroRows ? full - o : kZeroRows;
      groups(x, w + static_cast<size_t>(o) * in_dim, bias ? bias + o : kZeroBias, y + o, n / 4, row_bytes, lohi);
    }
    for (int o = full; o < out_dim; ++o) {  // the last 1..3 rows, one at a time
      const float* wr = w + static_cast<size_t>(o) * in_dim;
      float acc = bias ? bias[o] : 0.0f;
      for (int i = 0; i < in_dim; ++i) acc = fmaf(x[i], wr[i], acc);
      y[o] = acc < lohi[0] ? lohi[0] : acc > lohi[1] ? lohi[1] : acc;
    }
  }
}
}  // namespace

void fully_connected_f32(const float* x, const float* w, const float* bias, float* y, int batches, int in_dim,
                         int out_dim, float lo, float hi) {
  const float lohi[2] = {lo, hi};
  const RowGroups groups = lo > -INFINITY && !(hi < INFINITY) ? row_groups<Clamp::kLow> : row_groups<Clamp::kBoth>;
  if (batches == 1 && bias && (out_dim & 3) == 0 && out_dim > 0)  // the usual policy layer
    groups(x, w, bias, y, out_dim / 4, static_cast<uint32_t>(in_dim) * 4u, lohi);
  else
    fc_general(groups, x, w, bias, y, batches, in_dim, out_dim, lohi);
}

}  // namespace nnfc::nn::kernels
#endif  // NNFC_NN_KERNELS_M7
