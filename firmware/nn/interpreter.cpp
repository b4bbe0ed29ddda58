// Interpreter: binds a Model's plan to an arena and runs it.
#include "nn/interpreter.h"

#include <string.h>

#include "nn/text.h"

namespace nnfc::nn {

Status Interpreter::init(const ModelBase& model, void* arena, size_t arena_size, Error* error) {
  model_ = nullptr;
  arena_ = nullptr;
  Error local;
  Error* e = error ? error : &local;
  *e = Error{};
  if (!model.ok()) return Msg(e, Status::kBadArgument).s("model not opened"), e->status;
  if (!arena) return Msg(e, Status::kBadArgument).s("no arena (null pointer)"), e->status;
  if (reinterpret_cast<uintptr_t>(arena) % kArenaAlign != 0)
    return Msg(e, Status::kBadArgument).s("arena must be ").u(kArenaAlign).s("-byte aligned"), e->status;
  if (arena_size < model.arena_bytes())
    return Msg(e, Status::kArenaTooSmall).s("arena is ").u(arena_size).s(" bytes, model needs ").u(model.arena_bytes()),
           e->status;
  uint8_t* base = static_cast<uint8_t*>(arena);
  memset(base, 0, model.arena_bytes());
  for (size_t k = 0; k < model.num_steps(); ++k)
    if (model.step(k).init) model.step(k).init(model, model.step(k), base);
  model_ = &model;
  arena_ = base;
  return Status::kOk;
}

const void* Interpreter::tensor_data(size_t t) const {
  if (!model_ || t >= model_->num_tensors()) return nullptr;
  const TensorInfo& ti = model_->tensor(t);
  if (ti.data) return ti.data;
  if (ti.arena_offset < 0) return nullptr;
  return arena_ + ti.arena_offset;
}

void* Interpreter::input(size_t i) {
  if (!model_ || i >= model_->num_inputs()) return nullptr;
  return arena_ + model_->input(i).arena_offset;
}

const void* Interpreter::output(size_t i) const {
  if (!model_ || i >= model_->num_outputs()) return nullptr;
  return tensor_data(size_t(model_->output_index(i)));
}

float* Interpreter::input_f32(size_t i) {
  if (!model_ || i >= model_->num_inputs() || model_->input(i).type != TensorType::kFloat32) return nullptr;
  return static_cast<float*>(input(i));
}
int8_t* Interpreter::input_i8(size_t i) {
  if (!model_ || i >= model_->num_inputs() || model_->input(i).type != TensorType::kInt8) return nullptr;
  return static_cast<int8_t*>(input(i));
}
const float* Interpreter::output_f32(size_t i) const {
  if (!model_ || i >= model_->num_outputs() || model_->output(i).type != TensorType::kFloat32) return nullptr;
  return static_cast<const float*>(output(i));
}
const int8_t* Interpreter::output_i8(size_t i) const {
  if (!model_ || i >= model_->num_outputs() || model_->output(i).type != TensorType::kInt8) return nullptr;
  return static_cast<const int8_t*>(output(i));
}

Status Interpreter::invoke() {
  if (!model_) return Status::kBadArgument;
  const ModelBase& m = *model_;
  for (size_t k = 0; k < m.num_steps(); ++k) m.step(k).run(m, m.step(k), arena_);
  return Status::kOk;
}

}  // namespace nnfc::nn
