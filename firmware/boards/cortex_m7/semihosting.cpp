#include "semihosting.h"

namespace nnfc::m7 {
namespace {
constexpr uint32_t kSysOpen = 0x01;
constexpr uint32_t kSysClose = 0x02;
constexpr uint32_t kSysWrite0 = 0x04;
constexpr uint32_t kSysWrite = 0x05;
constexpr uint32_t kSysRead = 0x06;
constexpr uint32_t kSysFlen = 0x0C;
constexpr uint32_t kSysGetCmdline = 0x15;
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

bool semihost_cmdline(char* buf, uint32_t size) {
  uint32_t block[2] = {reinterpret_cast<uintptr_t>(buf), size};
  return semihost_call(kSysGetCmdline, block) == 0;
}

int32_t semihost_read_file(const char* path, void* buf, uint32_t capacity) {
  uint32_t len = 0;
  while (path[len]) ++len;
  const uint32_t open_block[3] = {reinterpret_cast<uintptr_t>(path), 1 /* "rb" */, len};
  const int32_t fd = static_cast<int32_t>(semihost_call(kSysOpen, open_block));
  if (fd < 0) return -1;
  const uint32_t fd_block[1] = {static_cast<uint32_t>(fd)};
  const int32_t size = static_cast<int32_t>(semihost_call(kSysFlen, fd_block));
  int32_t result = -1;
  if (size >= 0 && static_cast<uint32_t>(size) <= capacity) {
    const uint32_t read_block[3] = {static_cast<uint32_t>(fd), reinterpret_cast<uintptr_t>(buf),
                                    static_cast<uint32_t>(size)};
    if (semihost_call(kSysRead, read_block) == 0) result = size;  // returns the bytes NOT read
  }
  semihost_call(kSysClose, fd_block);
  return result;
}

bool semihost_write_file(const char* path, const void* buf, uint32_t size) {
  uint32_t len = 0;
  while (path[len]) ++len;
  const uint32_t open_block[3] = {reinterpret_cast<uintptr_t>(path), 5 /* "wb" */, len};
  const int32_t fd = static_cast<int32_t>(semihost_call(kSysOpen, open_block));
  if (fd < 0) return false;
  const uint32_t write_block[3] = {static_cast<uint32_t>(fd), reinterpret_cast<uintptr_t>(buf), size};
  const bool ok = semihost_call(kSysWrite, write_block) == 0;  // returns the bytes NOT written
  const uint32_t fd_block[1] = {static_cast<uint32_t>(fd)};
  return semihost_call(kSysClose, fd_block) == 0 && ok;
}

void semihost_exit(int status) {
  const uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<uint32_t>(status)};
  semihost_call(kSysExitExtended, block);
  for (;;) asm volatile("bkpt 0");  // the host did not stop us: halt here
}

}  // namespace nnfc::m7

// C entry points for syscalls.c.
extern "C" void nnfc_m7_semihost_write0(const char* text) { nnfc::m7::semihost_write0(text); }
extern "C" [[noreturn]] void nnfc_m7_semihost_exit(int status) { nnfc::m7::semihost_exit(status); }
