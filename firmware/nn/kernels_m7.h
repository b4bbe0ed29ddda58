// Compile-time choice of the Cortex-M7 float kernels (kernels_m7.cpp): on an Armv7E-M core with a
// double-precision FPv5 FPU (Cortex-M7 -mfpu=fpv5-d16: FMA and VMAXNM/VMINNM), fully_connected_f32
// is the hand-scheduled one; everywhere else kernels_float.cpp's portable loop. Define
// NNFC_NN_KERNELS_M7=0 to force the portable kernel (the benchmark's "before" image does).
#pragma once
#include <stdint.h>

#include "nn/kernels.h"

#ifndef NNFC_NN_KERNELS_M7
#if defined(__ARM_ARCH_7EM__) && defined(__ARM_FP) && (__ARM_FP & 8) && defined(__ARM_FEATURE_FMA)
#define NNFC_NN_KERNELS_M7 1
#else
#define NNFC_NN_KERNELS_M7 0
#endif
#endif

#if NNFC_NN_KERNELS_M7
namespace nnfc::nn::kernels::m7 {
// int8 FULLY_CONNECTED with the DSP extension (SXTB16 + SMLAD: two multiply-accumulates per
// instruction, four rows at a time); bit-identical to kernels::fully_connected_i8 (same int32
// accumulation, then TFLite's requantization). kernels_int8.cpp may forward to it on the M7.
void fully_connected_i8(const int8_t* x, const int8_t* w, const int32_t* bias, int8_t* y, int batches, int in_dim,
                        int out_dim, const FcInt8Params& p);
}  // namespace nnfc::nn::kernels::m7
#endif
