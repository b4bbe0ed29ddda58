// A tiny console on top of semihosting: text, integers and floats without printf (newlib's float
// formatting allocates, and the image must link no heap).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::m7::console {

void write(const char* text);
void write_int(int64_t value);
void write_uint(uint64_t value);
void write_hex(uint32_t value);  // 0x followed by 8 digits
// Float in scientific notation with `digits` significant digits (1..9), e.g. -1.02538919e+00;
// nan/inf spelled out. Good to the last printed digit for display and JSON.
void write_float(float value, int digits = 9);
// Formats into buf (NUL-terminated, at most size-1 chars); returns the length. Used by the above.
size_t format_int(char* buf, size_t size, int64_t value);
size_t format_float(char* buf, size_t size, float value, int digits = 9);

}  // namespace nnfc::m7::console
