// Arm semihosting (bkpt 0xAB): the console and the exit status under QEMU or a debugger.
// On a board without a debugger attached a semihosting call faults, so only images meant for QEMU
// (or a debug probe) use it.
#pragma once
#include <stdint.h>

namespace nnfc::m7 {

// Writes a NUL-terminated string to the host (QEMU: its stderr).
void semihost_write0(const char* text);
// Ends the program with an exit status (SYS_EXIT_EXTENDED); QEMU exits with `status`.
[[noreturn]] void semihost_exit(int status);

}  // namespace nnfc::m7
