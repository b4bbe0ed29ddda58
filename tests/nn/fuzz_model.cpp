// libFuzzer target: any byte string through Model::open, and an accepted model through invoke().
#include <stdint.h>
#include <string.h>

#include <memory>
#include <vector>

#include "nn/nn.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Exactly-sized, 16-aligned copy: reads past the end are caught by ASan.
  std::unique_ptr<uint8_t[]> copy(new (std::align_val_t(16)) uint8_t[size ? size : 1]);
  if (size) memcpy(copy.get(), data, size);
  static nnfc::nn::Model model;
  nnfc::nn::Error err;
  if (model.open(copy.get(), size, &err) != nnfc::nn::Status::kOk) {
    if (err.message[0] == 0) __builtin_trap();  // every error must say what is wrong
    return 0;
  }
  if (model.arena_bytes() > (1u << 22)) return 0;
  std::unique_ptr<uint8_t[]> arena(new (std::align_val_t(16)) uint8_t[model.arena_bytes() + 1]);
  nnfc::nn::Interpreter interp;
  if (interp.init(model, arena.get(), model.arena_bytes(), &err) != nnfc::nn::Status::kOk) __builtin_trap();
  interp.invoke();
  for (size_t i = 0; i < model.num_metadata(); ++i) (void)model.metadata(i);
  return 0;
}
