#include "console.h"

#include "core/text_builder.h"
#include "semihosting.h"

namespace nnfc::m7::console {
void write(const char* text) { semihost_write0(text); }

size_t format_int(char* buf, size_t size, int64_t value) {
  core::TextBuilder out(buf, size);
  out.put_int(value);
  return out.length();
}

size_t format_float(char* buf, size_t size, float value, int digits) {
  core::TextBuilder out(buf, size);
  if (digits < 1) digits = 1;
  if (digits > 9) digits = 9;
  if (value != value) {
    out.put("nan");
    return out.length();
  }
  double v = value;
  if (v < 0 || (v == 0 && 1.0f / value < 0)) {
    out.put('-');
    v = -v;
  }
  if (v > 3.5e38) {
    out.put("inf");
    return out.length();
  }
  // Scale into [1, 10) in double precision (exact enough for 9 digits of a float), then round.
  int exp10 = 0;
  if (v != 0) {
    while (v >= 10.0) {
      v /= 10.0;
      ++exp10;
    }
    while (v < 1.0) {
      v *= 10.0;
      --exp10;
    }
  }
  uint64_t scale = 1;
  for (int i = 1; i < digits; ++i) scale *= 10;
  uint64_t mant = static_cast<uint64_t>(v * static_cast<double>(scale) + 0.5);
  if (mant >= scale * 10) {  // rounding carried into a new digit (9.99.. -> 10.0)
    mant /= 10;
    ++exp10;
  }
  char tmp[10];
  for (int i = digits - 1; i >= 0; --i) {
    tmp[i] = static_cast<char>('0' + mant % 10);
    mant /= 10;
  }
  out.put(tmp[0]);
  if (digits > 1) {
    out.put('.');
    for (int i = 1; i < digits; ++i) out.put(tmp[i]);
  }
  out.put('e');
  out.put(exp10 < 0 ? '-' : '+');
  out.put_uint(static_cast<uint64_t>(exp10 < 0 ? -exp10 : exp10), 2);
  return out.length();
}

void write_int(int64_t value) {
  char buf[24];
  format_int(buf, sizeof buf, value);
  write(buf);
}

void write_uint(uint64_t value) {
  char buf[24];
  core::TextBuilder(buf, sizeof buf).put_uint(value);
  write(buf);
}

void write_hex(uint32_t value) {
  char buf[11] = "0x";
  for (int i = 0; i < 8; ++i) buf[2 + i] = "0123456789abcdef"[(value >> (28 - 4 * i)) & 0xF];
  buf[10] = '\0';
  write(buf);
}

void write_float(float value, int digits) {
  char buf[24];
  format_float(buf, sizeof buf, value, digits);
  write(buf);
}

}  // namespace nnfc::m7::console
