// libFuzzer target: any byte string through Model::open, and an accepted model through invoke().
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <memory>

#include "nn/nn.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Exactly-sized copy (malloc is 16-aligned here): reads past the end are caught by ASan.
  std::unique_ptr<uint8_t, decltype(&free)> copy(static_cast<uint8_t*>(malloc(size ? size : 1)), &free);
  if (size) memcpy(copy.get(), data, size);
  static nnfc::nn::Model model;
  nnfc::nn::Error err;
  if (model.open(copy.get(), size, &err) != nnfc::nn::Status::kOk) {
    if (err.message[0] == 0) __builtin_trap();  // every error must say what is wrong
    return 0;
  }
  if (model.arena_bytes() > (1u << 22)) return 0;
  std::unique_ptr<uint8_t, decltype(&free)> arena(
      static_cast<uint8_t*>(aligned_alloc(16, (model.arena_bytes() + 16) & ~size_t(15))), &free);
  nnfc::nn::Interpreter interp;
  if (interp.init(model, arena.get(), model.arena_bytes(), &err) != nnfc::nn::Status::kOk) __builtin_trap();
  interp.invoke();
  for (size_t i = 0; i < model.num_metadata(); ++i) (void)model.metadata(i);
  return 0;
}
