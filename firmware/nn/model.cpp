// Model::open and what a model reports of itself. open() runs three stages (nn/model_open.h): the
// FlatBuffer verified and read, the execution steps built and fused, the arena planned.
#include "nn/model.h"

#include <string.h>

#include "nn/model_open.h"

namespace nnfc::nn {

float TensorInfo::scale_at(uint32_t channel) const {
  if (!scales_ || channel >= num_scales) return scale;
  float v;
  memcpy(&v, scales_ + 4 * channel, 4);
  return v;
}

int32_t TensorInfo::zero_point_at(uint32_t channel) const {
  if (!zero_points_ || channel >= num_scales) return zero_point;
  int64_t v;
  memcpy(&v, zero_points_ + 8 * channel, 8);
  return int32_t(v);
}

uint64_t ModelBase::macs() const {
  uint64_t m = 0;
  for (size_t i = 0; i < s_.num_steps; ++i) {
    const auto& s = s_.steps[i];
    if (s.kind == detail::StepKind::kFcF32 || s.kind == detail::StepKind::kFcI8)
      m += uint64_t(s.batches) * uint64_t(s.in_dim) * uint64_t(s.out_dim);
  }
  return m;
}

uint64_t ModelBase::parameter_count() const {
  uint64_t n = 0;
  bool counted[kMaxTensors] = {};
  for (size_t i = 0; i < s_.num_ops; ++i) {
    const auto& op = s_.ops[i];
    if (op.op == BuiltinOp::kReshape) continue;  // its shape input is not a parameter
    for (int k = 0; k < op.num_inputs; ++k) {
      int t = op.inputs[k];
      if (t >= 0 && size_t(t) < kMaxTensors && s_.tensors[t].is_constant() && !counted[t]) {
        counted[t] = true;
        n += s_.tensors[t].num_elements;
      }
    }
  }
  return n;
}

Msg detail::op_error(Error* e, Status s, uint32_t k, BuiltinOp op) {
  Msg msg(e, s);
  msg.s("operator ").u(k).s(" (").s(builtin_op_name(int32_t(op))).s("): ");
  return msg;
}

Status ModelBase::open(const void* data, size_t size, Error* error) {
  Error local;
  Error* e = error ? error : &local;
  *e = Error{};
  s_ = detail::ModelState{};
  s_.base = static_cast<const uint8_t*>(data);
  s_.size = size;
  s_.tensors = tensors_;
  s_.ops = ops_;
  s_.steps = steps_;
  if (!tensors_) {
    Msg(e, Status::kBadArgument).s("model object has no tables (a prepared model cannot be reopened)");
    return e->status;
  }
  if (!data) {
    Msg(e, Status::kBadArgument).s("no model data (null pointer)");
    return e->status;
  }
  if (size > 0x7fffffffu) {
    Msg(e, Status::kTooLarge).s("file is ").u(size).s(" bytes, above 2 GiB");
    return e->status;
  }
  if (reinterpret_cast<uintptr_t>(data) % 4 != 0) {
    Msg(e, Status::kBadArgument).s("model data must be at least 4-byte aligned in memory");
    return e->status;
  }
  detail::OpenModel m{s_, tensors_, ops_, steps_, max_tensors_, max_ops_};
  if (!detail::read_model(m, e) || !detail::build_steps(m, e) || !detail::plan_arena(m, e)) {
    s_.num_tensors = s_.num_ops = s_.num_steps = 0;
    s_.num_metadata = 0;
    if (e->status == Status::kOk) Msg(e, Status::kMalformed).s("invalid model");
    return e->status;
  }
  s_.ok = true;
  *e = Error{};
  return Status::kOk;
}

}  // namespace nnfc::nn
