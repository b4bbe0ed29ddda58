// Instantiates the step kernel for every motor count and integrator. NNFC_KERNEL_NS names the ISA
// variant this file is compiled for (CMake builds it once per variant with different -m flags).
#include "sim/detail/step_kernel.h"

#include "sim/detail/kernel_dispatch.h"

namespace nnfc::sim::detail::NNFC_KERNEL_NS {

template <typename T, bool kRk4>
static void run_m(const KernelConstants<T>& c, const KernelLanes<T>& L, int motors) {
  constexpr int B = kKernelBlock;
  switch (motors) {
    case 1: step_block<T, 1, kRk4, B>(c, L); break;
    case 2: step_block<T, 2, kRk4, B>(c, L); break;
    case 3: step_block<T, 3, kRk4, B>(c, L); break;
    case 4: step_block<T, 4, kRk4, B>(c, L); break;
    case 5: step_block<T, 5, kRk4, B>(c, L); break;
    case 6: step_block<T, 6, kRk4, B>(c, L); break;
    case 7: step_block<T, 7, kRk4, B>(c, L); break;
    default: step_block<T, 8, kRk4, B>(c, L); break;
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
template void step_block_any<double>(const KernelConstants<double>&, const KernelLanes<double>&, int, bool);

}  // namespace nnfc::sim::detail::NNFC_KERNEL_NS
