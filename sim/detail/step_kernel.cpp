// Instantiates the step kernel for every motor count and integrator. NNFC_KERNEL_NS names the ISA
// variant this file is compiled for (CMake builds it once per variant with different -m flags).
#include "sim/detail/step_kernel.h"

#include "sim/detail/kernel_dispatch.h"

namespace nnfc::sim::detail::NNFC_KERNEL_NS {

template <typename T, bool kRk4>
static void run_m(const KernelConstants<T>& c, const KernelLanes<T>& L, int motors) {
  static_assert(kKernelBlock == kLanes);
  constexpr int W = NNFC_KERNEL_VECTOR_BYTES / static_cast<int>(sizeof(T));
  // The batch pads its motor count to 4, 6 or 8 with motors that never thrust.
  switch (motors) {
    case 4:
      step_block<T, W, 4, kRk4>(c, L);
      break;
    case 6:
      step_block<T, W, 6, kRk4>(c, L);
      break;
    default:
      step_block<T, W, 8, kRk4>(c, L);
      break;
  }
}

template <typename T>
void step_block_any(const KernelConstants<T>& c, const KernelLanes<T>& L, int motors, bool rk4) {
  if (rk4)
    run_m<T, true>(c, L, motors);
  else
    run_m<T, false>(c, L, motors);
}

template void step_block_any<float>(const KernelConstants<float>&, const KernelLanes<float>&, int, bool);
#if defined(NNFC_KERNEL_WITH_DOUBLE)  // double (tests, reference runs) only in the generic variant
template void step_block_any<double>(const KernelConstants<double>&, const KernelLanes<double>&, int, bool);
#endif

}  // namespace nnfc::sim::detail::NNFC_KERNEL_NS
