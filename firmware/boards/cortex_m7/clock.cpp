#include "clock.h"

namespace nnfc::m7 {
namespace {
struct SysTickRegs {
  volatile uint32_t ctrl, load, val, calib;
};
SysTickRegs& systick() { return *reinterpret_cast<SysTickRegs*>(0xE000E010); }
constexpr uint32_t kTicksPerMs = kCoreHz / 1000;
constexpr uint32_t kTicksPerUs = kCoreHz / 1000000;
static_assert(kTicksPerUs > 0, "core clock below 1 MHz");
static_assert(kTicksPerMs > 0 && kTicksPerMs <= 0x1000000, "SysTick reload must fit 24 bits");
constexpr uint32_t kCtrlEnable = 1u << 0, kCtrlTickInt = 1u << 1, kCtrlCoreClock = 1u << 2;

volatile uint32_t g_millis = 0;
bool g_running = false;
uint64_t g_last_us = 0;  // thread mode only
}  // namespace

void clock_start() {
  if (g_running) return;
  auto& st = systick();
  st.load = kTicksPerMs - 1;
  st.val = 0;
  st.ctrl = kCtrlEnable | kCtrlTickInt | kCtrlCoreClock;
  g_running = true;
}

bool clock_running() { return g_running; }

uint64_t clock_micros() {
  if (!g_running) return 0;
  // A wrap of the counter whose interrupt has not been taken yet shows as SysTick pending in ICSR:
  // count that millisecond here and re-read the counter, which is then surely past the wrap. A tick
  // handled between the reads shows as a changed g_millis: read again.
  volatile uint32_t& icsr = *reinterpret_cast<volatile uint32_t*>(0xE000ED04);
  constexpr uint32_t kPendStSet = 1u << 26;
  uint32_t base, ms, val;
  do {
    base = g_millis;
    ms = base;
    val = systick().val;
    if (icsr & kPendStSet) {
      val = systick().val;
      ++ms;
    }
  } while (base != g_millis);
  const uint32_t elapsed_ticks = kTicksPerMs - 1 - val;
  uint64_t t = static_cast<uint64_t>(ms) * 1000u + elapsed_ticks / kTicksPerUs;
  // QEMU reloads the counter before it marks the interrupt pending (its timer callback runs later),
  // so for a moment a wrapped counter is seen with neither a new g_millis nor PENDSTSET. Holding the
  // last value keeps the time monotonic through that window; on silicon it never triggers.
  if (t < g_last_us) t = g_last_us;
  g_last_us = t;
  return t;
}

}  // namespace nnfc::m7

extern "C" void SysTick_Handler() { nnfc::m7::g_millis = nnfc::m7::g_millis + 1; }
