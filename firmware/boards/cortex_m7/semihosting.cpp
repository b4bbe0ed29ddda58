#include "semihosting.h"

namespace nnfc::m7 {
namespace {
constexpr uint32_t kSysWrite0 = 0x04;
constexpr uint32_t kSysExitExtended = 0x20;
constexpr uint32_t kAdpStoppedApplicationExit = 0x20026;

inline uint32_t semihost_call(uint32_t op, const void* arg) {
  register uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
}  // namespace

void semihost_write0(const char* text) { semihost_call(kSysWrite0, text); }

void semihost_exit(int status) {
  const uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<uint32_t>(status)};
  semihost_call(kSysExitExtended, block);
  for (;;) asm volatile("bkpt 0");  // the host did not stop us: halt here
}

}  // namespace nnfc::m7

// C entry points for syscalls.c.
extern "C" void nnfc_m7_semihost_write0(const char* text) { nnfc::m7::semihost_write0(text); }
extern "C" [[noreturn]] void nnfc_m7_semihost_exit(int status) { nnfc::m7::semihost_exit(status); }
