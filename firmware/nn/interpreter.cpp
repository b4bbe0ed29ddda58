// Interpreter: binds a Model's plan to an arena and runs it.
#include "nn/interpreter.h"

#include <string.h>

#include "nn/kernels.h"
#include "nn/text.h"

namespace nnfc::nn {

using detail::Step;
using detail::StepKind;

Status Interpreter::init(const Model& model, void* arena, size_t arena_size, Error* error) {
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
    return Msg(e, Status::kArenaTooSmall).s("arena is ").u(arena_size).s(" bytes, model needs ").u(model.arena_bytes()), e->status;
  uint8_t* base = static_cast<uint8_t*>(arena);
  memset(base, 0, model.arena_bytes());
  // int8 requantization multipliers, once (TFLite computes them in Prepare).
  for (size_t k = 0; k < model.num_steps(); ++k) {
    const Step& s = model.step(k);
    if (s.kind == StepKind::kLutI8) {
      const bool tanh = model.op(size_t(s.op)).op == BuiltinOp::kTanh;
      const TensorInfo& in = model.tensor(size_t(s.a));
      const TensorInfo& out = model.tensor(size_t(s.out));
      kernels::build_lut_i8(tanh ? kernels::LutFunction::kTanh : kernels::LutFunction::kLogistic, in.scale,
                            in.zero_point, out.scale, out.zero_point, reinterpret_cast<int8_t*>(base + s.persistent));
      continue;
    }
    if (s.kind == StepKind::kBinaryI8) {
      const TensorInfo& a = model.tensor(size_t(s.a));
      const TensorInfo& b = model.tensor(size_t(s.b));
      const TensorInfo& out = model.tensor(size_t(s.out));
      kernels::binary_params_i8(kernels::BinaryOp(s.binop), a.scale, a.zero_point, b.scale, b.zero_point, out.scale,
                                out.zero_point, s.qlo, s.qhi,
                                reinterpret_cast<kernels::BinaryInt8Params*>(base + s.persistent));
      continue;
    }
    if (s.kind != StepKind::kFcI8) continue;
    const TensorInfo& in = model.tensor(size_t(s.a));
    const TensorInfo& w = model.tensor(size_t(s.b));
    const TensorInfo& out = model.tensor(size_t(s.out));
    const uint32_t n = s.per_channel ? uint32_t(s.out_dim) : 1u;
    int32_t* mult = reinterpret_cast<int32_t*>(base + s.persistent);
    int32_t* shift = mult + n;
    for (uint32_t c = 0; c < n; ++c) {
      const double real = double(in.scale) * double(w.scale_at(c)) / double(out.scale);
      int sh = 0;
      kernels::quantize_multiplier(real, &mult[c], &sh);
      shift[c] = sh;
    }
  }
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

namespace {
void pad_dims(const TensorInfo& t, int32_t* dims) {
  const int pad = kernels::kBroadcastRank - t.rank;
  for (int d = 0; d < kernels::kBroadcastRank; ++d) dims[d] = d < pad ? 1 : t.dims[d - pad];
}
}  // namespace

Status Interpreter::invoke() {
  if (!model_) return Status::kBadArgument;
  const Model& m = *model_;
  auto ptr = [&](int16_t t) -> const void* {
    const TensorInfo& ti = m.tensor(size_t(t));
    return ti.data ? static_cast<const void*>(ti.data) : static_cast<const void*>(arena_ + ti.arena_offset);
  };
  auto fptr = [&](int16_t t) { return static_cast<const float*>(ptr(t)); };
  for (size_t k = 0; k < m.num_steps(); ++k) {
    const Step& s = m.step(k);
    void* out = arena_ + m.tensor(size_t(s.out)).arena_offset;
    switch (s.kind) {
      case StepKind::kFcF32:
        kernels::fully_connected_f32(fptr(s.a), fptr(s.b), s.c >= 0 ? fptr(s.c) : nullptr, static_cast<float*>(out),
                                     s.batches, s.in_dim, s.out_dim, s.lo, s.hi);
        break;
      case StepKind::kFcI8: {
        const uint32_t n = s.per_channel ? uint32_t(s.out_dim) : 1u;
        const int32_t* mult = reinterpret_cast<const int32_t*>(arena_ + s.persistent);
        const kernels::FcInt8Params p{s.in_offset, s.out_offset, mult, mult + n, s.per_channel, s.qlo, s.qhi};
        kernels::fully_connected_i8(static_cast<const int8_t*>(ptr(s.a)), static_cast<const int8_t*>(ptr(s.b)),
                                    s.c >= 0 ? static_cast<const int32_t*>(ptr(s.c)) : nullptr,
                                    static_cast<int8_t*>(out), s.batches, s.in_dim, s.out_dim, p);
        break;
      }
      case StepKind::kBinaryF32:
        kernels::binary_f32(kernels::BinaryOp(s.binop), fptr(s.a), fptr(s.b), static_cast<float*>(out), s.n, s.lo, s.hi);
        break;
      case StepKind::kBinaryBroadcastF32: {
        int32_t da[kernels::kBroadcastRank], db[kernels::kBroadcastRank], dy[kernels::kBroadcastRank];
        pad_dims(m.tensor(size_t(s.a)), da);
        pad_dims(m.tensor(size_t(s.b)), db);
        pad_dims(m.tensor(size_t(s.out)), dy);
        kernels::binary_broadcast_f32(kernels::BinaryOp(s.binop), fptr(s.a), da, fptr(s.b), db,
                                      static_cast<float*>(out), dy, s.lo, s.hi);
        break;
      }
      case StepKind::kClampF32:
        kernels::clamp_f32(fptr(s.a), static_cast<float*>(out), s.n, s.lo, s.hi);
        break;
      case StepKind::kTanhF32:
        kernels::tanh_f32(fptr(s.a), static_cast<float*>(out), s.n);
        break;
      case StepKind::kLogisticF32:
        kernels::logistic_f32(fptr(s.a), static_cast<float*>(out), s.n);
        break;
      case StepKind::kCopy:
        memmove(out, ptr(s.a), s.n);
        break;
      case StepKind::kQuantize:
        kernels::quantize_f32_i8(fptr(s.a), static_cast<int8_t*>(out), s.n, s.scale, s.zero_point);
        break;
      case StepKind::kBinaryI8: {
        int32_t da[kernels::kBroadcastRank], db[kernels::kBroadcastRank], dy[kernels::kBroadcastRank];
        pad_dims(m.tensor(size_t(s.a)), da);
        pad_dims(m.tensor(size_t(s.b)), db);
        pad_dims(m.tensor(size_t(s.out)), dy);
        kernels::binary_broadcast_i8(static_cast<const int8_t*>(ptr(s.a)), da, static_cast<const int8_t*>(ptr(s.b)), db,
                                     static_cast<int8_t*>(out), dy,
                                     *reinterpret_cast<const kernels::BinaryInt8Params*>(arena_ + s.persistent));
        break;
      }
      case StepKind::kLutI8:
        kernels::lut_i8(static_cast<const int8_t*>(ptr(s.a)), static_cast<int8_t*>(out), s.n,
                        reinterpret_cast<const int8_t*>(arena_ + s.persistent));
        break;
      case StepKind::kDequantize:
        kernels::dequantize_i8_f32(static_cast<const int8_t*>(ptr(s.a)), static_cast<float*>(out), s.n, s.scale,
                                   s.zero_point);
        break;
    }
  }
  return Status::kOk;
}

}  // namespace nnfc::nn
