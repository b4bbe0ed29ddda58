// Error::message built with core::TextBuilder (no printf on the firmware side). Internal to nn/.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "core/text_builder.h"
#include "nn/status.h"

namespace nnfc::nn {

class Msg {
 public:
  Msg(Error* e, Status s);
  Msg& s(const char* text);
  Msg& name(const char* text);  // a name from the file, quoted and cut to 40 characters
  Msg& u(uint64_t v);
  Msg& i(int64_t v);

 private:
  core::TextBuilder t_;
};

}  // namespace nnfc::nn
