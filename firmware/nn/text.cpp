#include "nn/text.h"

namespace nnfc::nn {

Msg::Msg(Error* e, Status s) : t_(e ? e->message : nullptr, e ? sizeof(e->message) : 0) {
  if (e) e->status = s;
}

Msg& Msg::s(const char* text) {
  t_.put(text);
  return *this;
}

Msg& Msg::name(const char* text) {
  constexpr size_t kMaxName = 40;
  size_t n = 0;
  while (n < kMaxName && text[n]) ++n;
  t_.put('\'').put(text, kMaxName);
  if (text[n]) t_.put("...");
  t_.put('\'');
  return *this;
}

Msg& Msg::u(uint64_t v) {
  t_.put_uint(v);
  return *this;
}

Msg& Msg::i(int64_t v) {
  t_.put_int(v);
  return *this;
}

}  // namespace nnfc::nn
