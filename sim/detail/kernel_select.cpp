#include "sim/detail/kernel_dispatch.h"

#include <cstdlib>
#include <cstring>

namespace nnfc::sim::detail {

namespace {
enum class Isa { kGeneric, kAvx2, kAvx512 };
// NNFC_SIM_KERNEL=generic|avx2 caps the choice (tests compare the variants bitwise).
Isa best_isa() {
  const char* cap = std::getenv("NNFC_SIM_KERNEL");
  const bool allow512 = !cap || std::strcmp(cap, "avx512") == 0;
  const bool allow2 = allow512 || std::strcmp(cap, "avx2") == 0;
  (void)allow2;
#if defined(NNFC_SIM_HAVE_AVX512)
  if (allow512 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq"))
    return Isa::kAvx512;
#endif
#if defined(NNFC_SIM_HAVE_AVX2)
  if (allow2 && __builtin_cpu_supports("avx2")) return Isa::kAvx2;
#endif
  return Isa::kGeneric;
}
}  // namespace

template <typename T>
StepBlockFn<T> select_kernel() {
  switch (best_isa()) {
#if defined(NNFC_SIM_HAVE_AVX512)
    case Isa::kAvx512: return &avx512::step_block_any<T>;
#endif
#if defined(NNFC_SIM_HAVE_AVX2)
    case Isa::kAvx2: return &avx2::step_block_any<T>;
#endif
    default: return &generic::step_block_any<T>;
  }
}
template StepBlockFn<float> select_kernel<float>();
template <>
StepBlockFn<double> select_kernel<double>() {  // double is for tests and reference runs: one variant
  return &generic::step_block_any<double>;
}

const char* kernel_name() {
  switch (best_isa()) {
    case Isa::kAvx512: return "avx512";
    case Isa::kAvx2: return "avx2";
    default: return "generic";
  }
}

}  // namespace nnfc::sim::detail
