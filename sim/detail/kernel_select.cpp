#include "sim/detail/kernel_dispatch.h"

#include "sim/cpu_dispatch.h"

namespace nnfc::sim::detail {

namespace {
// The widest step kernel this build has and this CPU runs; NNFC_SIM_KERNEL=generic|avx2|avx512 caps it
// (tests compare the variants bitwise). Read on every call: tests change the variable between batches.
Isa best_isa() {
#if defined(NNFC_SIM_HAVE_AVX512)
  return pick_isa("NNFC_SIM_KERNEL", Isa::kAvx512);
#elif defined(NNFC_SIM_HAVE_AVX2)
  return pick_isa("NNFC_SIM_KERNEL", Isa::kAvx2);
#else
  return pick_isa("NNFC_SIM_KERNEL", Isa::kGeneric);
#endif
}
}  // namespace

template <typename T>
StepBlockFn<T> select_kernel() {
  switch (best_isa()) {
#if defined(NNFC_SIM_HAVE_AVX512)
    case Isa::kAvx512:
      return &avx512::step_block_any<T>;
#endif
#if defined(NNFC_SIM_HAVE_AVX2)
    case Isa::kAvx2:
      return &avx2::step_block_any<T>;
#endif
    default:
      return &generic::step_block_any<T>;
  }
}
template StepBlockFn<float> select_kernel<float>();
template <>
StepBlockFn<double> select_kernel<double>() {  // double is for tests and reference runs: one variant
  return &generic::step_block_any<double>;
}

const char* kernel_name() { return isa_name(best_isa()); }

}  // namespace nnfc::sim::detail
