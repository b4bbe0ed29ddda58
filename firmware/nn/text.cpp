#include "nn/text.h"

namespace nnfc::nn {

Msg::Msg(Error* e, Status s) : e_(e) {
  if (e_) {
    e_->status = s;
    e_->message[0] = 0;
  }
}

Msg& Msg::s(const char* text) {
  for (size_t k = 0; text[k]; ++k) put(text[k]);
  return *this;
}

Msg& Msg::name(const char* text) {
  put('\'');
  size_t k = 0;
  for (; text[k] && k < 40; ++k) put(text[k]);
  if (text[k]) s("...");
  put('\'');
  return *this;
}

Msg& Msg::u(uint64_t v) {
  char tmp[24];
  int k = 0;
  do {
    tmp[k++] = char('0' + v % 10);
    v /= 10;
  } while (v);
  while (k) put(tmp[--k]);
  return *this;
}

Msg& Msg::i(int64_t v) {
  if (v < 0) {
    put('-');
    return u(uint64_t(0) - uint64_t(v));
  }
  return u(uint64_t(v));
}

void Msg::put(char c) {
  if (!e_ || len_ + 1 >= sizeof(e_->message)) return;
  e_->message[len_++] = c;
  e_->message[len_] = 0;
}

}  // namespace nnfc::nn
