// The Cortex-M7 board clock: SysTick interrupting every millisecond plus its down-counter for the
// sub-millisecond part, giving a monotonic microsecond time. Started by clock_start(); images that
// count instructions leave it off so that no interrupt lands inside a measured region.
#pragma once
#include <stdint.h>

#include "core/clock.h"

#ifndef NNFC_M7_CORE_HZ
#define NNFC_M7_CORE_HZ 25000000u  // QEMU mps2-an500 SysTick reference; STM32H743 builds: 480 MHz
#endif

namespace nnfc::m7 {

inline constexpr uint32_t kCoreHz = NNFC_M7_CORE_HZ;

void clock_start();
bool clock_running();
// Microseconds since clock_start() (0 before). Safe to call from thread mode at any time.
uint64_t clock_micros();

// The firmware clock interface on this board (starts the timer on construction).
class SysTickClock final : public core::Clock {
 public:
  SysTickClock() { clock_start(); }
  uint64_t now_us() const override { return clock_micros(); }
};

}  // namespace nnfc::m7
