// FULLY_CONNECTED float32 for the Cortex-M7 (FPv5-D16), selected by kernels_m7.h.
//
// Four output rows at a time: their accumulators live in s0-s3 (started from the bias), the input is
// read in chunks of up to 8 floats into s8-s15 with one VLDM, each row's weights for that chunk with one
// VLDM into s16-s23 / s24-s31, then one VFMA per multiply-accumulate. Per 32 MACs that is 5 loads and 32
// FMAs; the clamp is VMAXNM/VMINNM, the four results leave with one VSTM. Weights are read in place,
// row-major [out][in] as TFLite stores them. The sum order differs from the portable kernel (bias first,
// fused multiply-add), so results agree to float rounding, not bit for bit.
#include "nn/kernels_m7.h"

#if NNFC_NN_KERNELS_M7
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "nn/kernels.h"

// One input chunk of N floats against four weight rows: rows 0/1 then rows 2/3, each pair's FMAs
// interleaved so that consecutive FMAs do not depend on each other.
#define NNFC_M7_F(a, b, x, w0, w1) "vfma.f32 %[" #a "], s" #x ", s" #w0 "\n\tvfma.f32 %[" #b "], s" #x ", s" #w1 "\n\t"
#define NNFC_M7_FMA_1(a, b) NNFC_M7_F(a, b, 8, 16, 24)
#define NNFC_M7_FMA_2(a, b) NNFC_M7_FMA_1(a, b) NNFC_M7_F(a, b, 9, 17, 25)
#define NNFC_M7_FMA_3(a, b) NNFC_M7_FMA_2(a, b) NNFC_M7_F(a, b, 10, 18, 26)
#define NNFC_M7_FMA_4(a, b) NNFC_M7_FMA_3(a, b) NNFC_M7_F(a, b, 11, 19, 27)
#define NNFC_M7_FMA_5(a, b) NNFC_M7_FMA_4(a, b) NNFC_M7_F(a, b, 12, 20, 28)
#define NNFC_M7_FMA_6(a, b) NNFC_M7_FMA_5(a, b) NNFC_M7_F(a, b, 13, 21, 29)
#define NNFC_M7_FMA_7(a, b) NNFC_M7_FMA_6(a, b) NNFC_M7_F(a, b, 14, 22, 30)
#define NNFC_M7_FMA_8(a, b) NNFC_M7_FMA_7(a, b) NNFC_M7_F(a, b, 15, 23, 31)
#define NNFC_M7_REGS_1 "{s8}", "{s16}", "{s24}"
#define NNFC_M7_REGS_2 "{s8-s9}", "{s16-s17}", "{s24-s25}"
#define NNFC_M7_REGS_3 "{s8-s10}", "{s16-s18}", "{s24-s26}"
#define NNFC_M7_REGS_4 "{s8-s11}", "{s16-s19}", "{s24-s27}"
#define NNFC_M7_REGS_5 "{s8-s12}", "{s16-s20}", "{s24-s28}"
#define NNFC_M7_REGS_6 "{s8-s13}", "{s16-s21}", "{s24-s29}"
#define NNFC_M7_REGS_7 "{s8-s14}", "{s16-s22}", "{s24-s30}"
#define NNFC_M7_REGS_8 "{s8-s15}", "{s16-s23}", "{s24-s31}"
#define NNFC_M7_CHUNK_TEXT(xr, w0r, w1r, fma01, fma23)                                    \
  "vldmia %[x]!, " xr "\n\tvldmia %[w0]!, " w0r "\n\tvldmia %[w1]!, " w1r "\n\t" fma01 \
  "vldmia %[w2]!, " w0r "\n\tvldmia %[w3]!, " w1r "\n\t" fma23
#define NNFC_M7_CHUNK_TEXT_N(regs, fma01, fma23) NNFC_M7_CHUNK_TEXT(regs, fma01, fma23)
#define NNFC_M7_CHUNK(n)                                                                              \
  asm volatile(NNFC_M7_CHUNK_TEXT_N(NNFC_M7_REGS_##n, NNFC_M7_FMA_##n(a0, a1), NNFC_M7_FMA_##n(a2, a3)) \
               : [a0] "+t"(a0), [a1] "+t"(a1), [a2] "+t"(a2), [a3] "+t"(a3), [x] "+r"(xp),          \
                 [w0] "+r"(w0), [w1] "+r"(w1), [w2] "+r"(w2), [w3] "+r"(w3)                          \
               : "m"(*(const float(*)[n])xp)                                                          \
               : "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "s16", "s17", "s18", "s19",    \
                 "s20", "s21", "s22", "s23", "s24", "s25", "s26", "s27", "s28", "s29", "s30", "s31",  \
                 "memory")

namespace nnfc::nn::kernels {
namespace {

enum class Clamp { kNone, kLow, kHigh, kBoth };

// Four rows: accumulators pinned to s0-s3 across the chunk statements (local register variables are
// guaranteed in their register at each asm statement).
template <Clamp C>
inline void four_rows(const float* x, const float* w0, const float* w1, const float* w2, const float* w3,
                      const float* bias4, float* y4, int in_dim, float lo, float hi) {
  register float a0 asm("s0");
  register float a1 asm("s1");
  register float a2 asm("s2");
  register float a3 asm("s3");
  asm volatile("vldmia %[b], {s0-s3}"
               : "=t"(a0), "=t"(a1), "=t"(a2), "=t"(a3)
               : [b] "r"(bias4), "m"(*(const float(*)[4])bias4));
  const float* xp = x;
  int n = in_dim;
  for (; n >= 16; n -= 16) {
    NNFC_M7_CHUNK(8);
    NNFC_M7_CHUNK(8);
  }
  if (n >= 8) {
    NNFC_M7_CHUNK(8);
    n -= 8;
  }
  switch (n) {
    case 7: NNFC_M7_CHUNK(7); break;
    case 6: NNFC_M7_CHUNK(6); break;
    case 5: NNFC_M7_CHUNK(5); break;
    case 4: NNFC_M7_CHUNK(4); break;
    case 3: NNFC_M7_CHUNK(3); break;
    case 2: NNFC_M7_CHUNK(2); break;
    case 1: NNFC_M7_CHUNK(1); break;
    default: break;
  }
  if constexpr (C == Clamp::kLow || C == Clamp::kBoth)
    asm("vmaxnm.f32 %[a0], %[a0], %[l]\n\tvmaxnm.f32 %[a1], %[a1], %[l]\n\t"
        "vmaxnm.f32 %[a2], %[a2], %[l]\n\tvmaxnm.f32 %[a3], %[a3], %[l]"
        : [a0] "+t"(a0), [a1] "+t"(a1), [a2] "+t"(a2), [a3] "+t"(a3)
        : [l] "t"(lo));
  if constexpr (C == Clamp::kHigh || C == Clamp::kBoth)
    asm("vminnm.f32 %[a0], %[a0], %[h]\n\tvminnm.f32 %[a1], %[a1], %[h]\n\t"
        "vminnm.f32 %[a2], %[a2], %[h]\n\tvminnm.f32 %[a3], %[a3], %[h]"
        : [a0] "+t"(a0), [a1] "+t"(a1), [a2] "+t"(a2), [a3] "+t"(a3)
        : [h] "t"(hi));
  asm volatile("vstmia %[y], {s0-s3}"
               : "=m"(*(float(*)[4])y4)
               : [y] "r"(y4), "t"(a0), "t"(a1), "t"(a2), "t"(a3));
}

const float kZeroBias[4] = {0, 0, 0, 0};

template <Clamp C>
void fc(const float* x, const float* w, const float* bias, float* y, int batches, int in_dim, int out_dim,
        float lo, float hi) {
  const size_t row = static_cast<size_t>(in_dim);
  for (int b = 0; b < batches; ++b, x += in_dim, y += out_dim) {
    int o = 0;
    for (; o + 4 <= out_dim; o += 4) {
      const float* w0 = w + static_cast<size_t>(o) * row;
      four_rows<C>(x, w0, w0 + row, w0 + 2 * row, w0 + 3 * row, bias ? bias + o : kZeroBias, y + o, in_dim,
                   lo, hi);
    }
    if (o < out_dim) {  // 1 to 3 rows left: run four with the missing ones repeating the last row
      const int left = out_dim - o;
      float b4[4] = {0, 0, 0, 0}, y4[4];
      for (int k = 0; k < left; ++k) b4[k] = bias ? bias[o + k] : 0.0f;
      const float* r[4];
      for (int k = 0; k < 4; ++k) r[k] = w + static_cast<size_t>(o + (k < left ? k : left - 1)) * row;
      four_rows<C>(x, r[0], r[1], r[2], r[3], b4, y4, in_dim, lo, hi);
      for (int k = 0; k < left; ++k) y[o + k] = y4[k];
    }
  }
}

}  // namespace

void fully_connected_f32(const float* x, const float* w, const float* bias, float* y, int batches, int in_dim,
                         int out_dim, float lo, float hi) {
  const bool low = lo > -INFINITY, high = hi < INFINITY;
  if (low && high) fc<Clamp::kBoth>(x, w, bias, y, batches, in_dim, out_dim, lo, hi);
  else if (low) fc<Clamp::kLow>(x, w, bias, y, batches, in_dim, out_dim, lo, hi);
  else if (high) fc<Clamp::kHigh>(x, w, bias, y, batches, in_dim, out_dim, lo, hi);
  else fc<Clamp::kNone>(x, w, bias, y, batches, in_dim, out_dim, lo, hi);
}

}  // namespace nnfc::nn::kernels
#endif  // NNFC_NN_KERNELS_M7
