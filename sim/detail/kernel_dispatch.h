// The kernel variants (one per instruction set, same arithmetic) and the choice among them at run time.
#pragma once
#include "sim/detail/kernel_types.h"

namespace nnfc::sim::detail {

inline constexpr int kKernelBlock = 16;

#define NNFC_DECLARE_KERNEL_VARIANT(ns)                                                            \
  namespace ns {                                                                                   \
  template <typename T>                                                                            \
  void step_block_any(const KernelConstants<T>& c, const KernelLanes<T>& L, int motors, bool rk4); \
  }
NNFC_DECLARE_KERNEL_VARIANT(generic)
NNFC_DECLARE_KERNEL_VARIANT(avx2)
NNFC_DECLARE_KERNEL_VARIANT(avx512)
#undef NNFC_DECLARE_KERNEL_VARIANT

template <typename T>
using StepBlockFn = void (*)(const KernelConstants<T>&, const KernelLanes<T>&, int, bool);

// Motor counts the kernel is built for; a batch pads its motors up to the next one.
inline int kernel_motor_count(int motors) { return motors <= 4 ? 4 : motors <= 6 ? 6 : 8; }

// The widest variant this CPU runs (and this build has); name() for reports.
template <typename T>
StepBlockFn<T> select_kernel();
template <>
StepBlockFn<double> select_kernel<double>();  // always the generic variant
const char* kernel_name();

}  // namespace nnfc::sim::detail
