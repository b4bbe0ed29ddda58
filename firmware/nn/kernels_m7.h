// Compile-time choice of the Cortex-M7 float kernels (kernels_m7.cpp): on an Armv7E-M core with a
// double-precision FPv5 FPU (Cortex-M7 -mfpu=fpv5-d16: FMA and VMAXNM/VMINNM), fully_connected_f32
// is the hand-scheduled one; everywhere else kernels_float.cpp's portable loop. Define
// NNFC_NN_KERNELS_M7=0 to force the portable kernel (the benchmark's "before" image does).
#pragma once

#ifndef NNFC_NN_KERNELS_M7
#if defined(__ARM_ARCH_7EM__) && defined(__ARM_FP) && (__ARM_FP & 8) && defined(__ARM_FEATURE_FMA)
#define NNFC_NN_KERNELS_M7 1
#else
#define NNFC_NN_KERNELS_M7 0
#endif
#endif
