// Bounded text building for the firmware side, without printf (newlib's pulls in malloc and float
// formatting on the target): appends to a caller's buffer, keeps it NUL-terminated after every append,
// and drops whatever does not fit (the text is cut, never overrun). Header-only, so nn/ uses it without
// linking core. The appends are kept out of line ([[gnu::noinline]]: one copy per image, not one per
// call site) because on the Cortex-M7 these messages are start-up code, where size counts, not speed.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::core {

class TextBuilder {
 public:
  // `size` bytes at `buf`, room for size - 1 characters and the NUL; buf null or size 0 keeps nothing.
  TextBuilder(char* buf, size_t size) : buf_(size ? buf : nullptr), size_(buf ? size : 0) {
    if (buf_) buf_[0] = '\0';
  }

  [[gnu::noinline]] TextBuilder& put(char c) {
    if (len_ + 1 < size_) {
      buf_[len_++] = c;
      buf_[len_] = '\0';
    }
    return *this;
  }
  [[gnu::noinline]] TextBuilder& put(const char* s) {
    while (*s) put(*s++);
    return *this;
  }
  // At most max_chars characters of s (for fixed-size fields that need not be NUL-terminated).
  [[gnu::noinline]] TextBuilder& put(const char* s, size_t max_chars) {
    for (size_t i = 0; i < max_chars && s[i]; ++i) put(s[i]);
    return *this;
  }
  // Decimal, at least min_digits digits (zero-padded).
  [[gnu::noinline]] TextBuilder& put_uint(uint64_t v, int min_digits = 1) {
    char tmp[20];  // 2^64 - 1 has 20 digits
    int k = 0;
    do {
      tmp[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v || (k < min_digits && k < 20));
    while (k) put(tmp[--k]);
    return *this;
  }
  TextBuilder& put_int(int64_t v) {
    if (v >= 0) return put_uint(static_cast<uint64_t>(v));
    put('-');
    return put_uint(uint64_t(0) - static_cast<uint64_t>(v));  // also right for INT64_MIN
  }

  size_t length() const { return len_; }

 private:
  char* buf_;
  size_t size_;
  size_t len_ = 0;
};

}  // namespace nnfc::core
