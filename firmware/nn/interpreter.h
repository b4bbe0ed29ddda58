// Runs an opened Model on a caller-provided arena. No heap: the arena holds every activation tensor
// (placed by the static planner, buffers reused) and the per-op data precomputed by init() (int8
// requantization multipliers). One Interpreter per arena; the Model may be shared (it is read-only).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "nn/model.h"

namespace nnfc::nn {

class Interpreter {
 public:
  // arena: at least model.arena_bytes() bytes, aligned to kArenaAlign (16). The Model must outlive this.
  Status init(const ModelBase& model, void* arena, size_t arena_size, Error* error = nullptr);
  bool ok() const { return model_ != nullptr; }

  // Graph inputs/outputs in the arena. Typed accessors return nullptr if the tensor has another type.
  void* input(size_t i);
  const void* output(size_t i) const;
  float* input_f32(size_t i);
  int8_t* input_i8(size_t i);
  const float* output_f32(size_t i) const;
  const int8_t* output_i8(size_t i) const;
  // Any activation tensor (nullptr for constants); for tests and `nnfc inspect`.
  const void* tensor_data(size_t tensor_index) const;

  // Runs every operator in order. Returns kBadArgument if init() did not succeed; otherwise kOk
  // (everything that can fail was checked by Model::open and init).
  Status invoke();

 private:
  const ModelBase* model_ = nullptr;
  uint8_t* arena_ = nullptr;
};

}  // namespace nnfc::nn
