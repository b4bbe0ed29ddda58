// The flight image's main: starts the flight firmware (flight_firmware.h) and runs it on the image's
// input source (flight_input.h) until the input ends; the source's verdict is the exit status. The free
// stack is painted first and its deepest use over the flight reported (`nnfc bench m7`:
// flight_stack_bytes).
#include <stdint.h>

#include "console.h"
#include "flight/flight_firmware.h"
#include "flight/flight_input.h"

extern "C" uint32_t _sstack[];

namespace {
constexpr uint32_t kPaint = 0xA5A5A5A5u;

__attribute__((noinline)) uint32_t* stack_pointer() {
  uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}
}  // namespace

int main() {
  namespace con = nnfc::m7::console;
  namespace fl = nnfc::m7_flight;
  uint32_t* const sp = stack_pointer() - 16;
  for (uint32_t* p = _sstack; p < sp; ++p) *p = kPaint;
  const char* why = nullptr;
  if (!fl::init(&why) || !fl::input::begin(&why)) {
    con::write("flight image: ");
    con::write(why);
    con::write("\n");
    return 1;
  }
  while (fl::input::next()) {
  }
  const int status = fl::input::end();
  uint32_t* low = _sstack;
  while (low < sp && *low == kPaint) ++low;
  con::write("bench: flight_stack_bytes=");
  con::write_uint(reinterpret_cast<uintptr_t>(sp) - reinterpret_cast<uintptr_t>(low) + 64);
  con::write("\n");
  return status;
}
