// A tiny message builder for Error::message (no printf on the firmware side). Internal to nn/.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "nn/status.h"

namespace nnfc::nn {

class Msg {
 public:
  Msg(Error* e, Status s) : e_(e) {
    if (e_) {
      e_->status = s;
      e_->message[0] = 0;
    }
  }
  Msg& s(const char* text) {
    for (size_t i = 0; text[i]; ++i) put(text[i]);
    return *this;
  }
  // A name from the file, quoted and cut to 40 characters.
  Msg& name(const char* text) {
    put('\'');
    size_t i = 0;
    for (; text[i] && i < 40; ++i) put(text[i]);
    if (text[i]) s("...");
    put('\'');
    return *this;
  }
  Msg& u(uint64_t v) {
    char tmp[24];
    int k = 0;
    do { tmp[k++] = char('0' + v % 10); v /= 10; } while (v);
    while (k) put(tmp[--k]);
    return *this;
  }
  Msg& i(int64_t v) {
    if (v < 0) { put('-'); return u(uint64_t(0) - uint64_t(v)); }
    return u(uint64_t(v));
  }

 private:
  void put(char c) {
    if (!e_ || len_ + 1 >= sizeof(e_->message)) return;
    e_->message[len_++] = c;
    e_->message[len_] = 0;
  }
  Error* e_;
  size_t len_ = 0;
};

}  // namespace nnfc::nn
