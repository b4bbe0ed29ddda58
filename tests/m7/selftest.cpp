// Board self-test on the emulated Cortex-M7: exits 0 when every check passes, 1 otherwise.
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "clock.h"
#include "console.h"

namespace con = nnfc::m7::console;

namespace {
int g_failures = 0;

void check(bool ok, const char* what) {
  con::write(ok ? "  ok   " : "  FAIL ");
  con::write(what);
  con::write("\n");
  if (!ok) ++g_failures;
}

bool formats_as(float v, int digits, const char* expected) {
  char buf[24];
  con::format_float(buf, sizeof buf, v, digits);
  if (strcmp(buf, expected) == 0) return true;
  con::write("    got ");
  con::write(buf);
  con::write(", expected ");
  con::write(expected);
  con::write("\n");
  return false;
}

// .data must be copied from flash, .bss zeroed, constructors run before main.
volatile uint32_t g_data_word = 0xC0FFEE42u;
volatile float g_data_float = 1.5f;
uint32_t g_bss_words[64];
struct Constructed {
  int value;
  Constructed() : value(42) {}
};
Constructed g_constructed;

// Kept out of line so the compiler cannot fold the arithmetic at compile time.
__attribute__((noinline)) float fused(float a, float b, float c) { return fmaf(a, b, c); }
__attribute__((noinline)) double dsqrt(double x) { return sqrt(x); }
}  // namespace

int main() {
  con::write("m7_selftest\n");
  check(g_data_word == 0xC0FFEE42u && g_data_float == 1.5f, ".data initialised from flash");
  bool zero = true;
  for (uint32_t w : g_bss_words) zero = zero && w == 0;
  check(zero, ".bss zeroed");
  check(g_constructed.value == 42, "static constructor ran");

  // FPU: single and double precision, fused multiply-add, square root.
  volatile float x = 3.0f;
  check(x * x == 9.0f, "float multiply");
  check(fused(1.0f + 0x1p-23f, 1.0f - 0x1p-23f, -1.0f) == -0x1p-46f, "fmaf is fused (single rounding)");
  check(dsqrt(2.0) > 1.41421356237 && dsqrt(2.0) < 1.41421356238, "double sqrt");

  // Console number formatting (no printf in the image).
  check(formats_as(-1.0253891944885254f, 9, "-1.02538919e+00"), "format_float -1.0253891");
  check(formats_as(0.0f, 3, "0.00e+00"), "format_float 0");
  check(formats_as(9.9999f, 3, "1.00e+01"), "format_float rounds up into a new digit");
  check(formats_as(1.0e-7f, 2, "1.0e-07"), "format_float small");
  char ibuf[24];
  con::format_int(ibuf, sizeof ibuf, INT64_MIN);
  check(strcmp(ibuf, "-9223372036854775808") == 0, "format_int INT64_MIN");

  // Clock: stopped before start, then monotonic and advancing (QEMU's SysTick follows host time).
  check(nnfc::m7::clock_micros() == 0 && !nnfc::m7::clock_running(), "clock reads 0 before start");
  nnfc::m7::clock_start();
  uint64_t t0 = nnfc::m7::clock_micros(), prev = t0;
  bool monotonic = true;
  for (uint32_t i = 0; i < 200000000u && prev - t0 < 20000; ++i) {
    uint64_t t = nnfc::m7::clock_micros();
    monotonic = monotonic && t >= prev;
    prev = t;
  }
  check(monotonic, "clock monotonic");
  check(prev - t0 >= 20000, "clock advanced 20 ms (SysTick interrupts arrive)");

  // The same time through the firmware clock interface.
  nnfc::m7::SysTickClock board_clock;
  const nnfc::core::Clock& clock = board_clock;
  const uint64_t c0 = clock.now_us();
  check(c0 >= prev, "SysTickClock::now_us continues clock_micros");

#ifdef NNFC_M7_INJECT_FAILURE
  check(g_constructed.value == 43, "deliberately failing check");
#endif
  con::write(g_failures ? "m7_selftest: FAILED\n" : "m7_selftest: passed\n");
  return g_failures ? 1 : 0;
}
