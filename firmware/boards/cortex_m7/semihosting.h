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
// The program's command line (QEMU: the kernel path, then -append's text), NUL-terminated in buf.
// False if the host gives none or it does not fit.
bool semihost_cmdline(char* buf, uint32_t size);
// Reads a whole host file into buf; returns its size, or -1 if it cannot be opened or read, or is
// larger than `capacity`.
int32_t semihost_read_file(const char* path, void* buf, uint32_t capacity);

// Writes buf to a host file (created or truncated); false if it cannot be opened or written.
bool semihost_write_file(const char* path, const void* buf, uint32_t size);

}  // namespace nnfc::m7
