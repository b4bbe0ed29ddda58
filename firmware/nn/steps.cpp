// The plan's step functions: one per StepKind, each binding a step's tensors to its kernel. Plans point
// at these (Step::run / Step::init), so an image links only the kernels its plans use; only
// Model::open's planner (step_run_fn) references them all.
#include <string.h>

#include "nn/steps.h"

#include "nn/kernels.h"

namespace nnfc::nn::detail {
namespace {

inline const void* ptr(const ModelBase& m, int16_t t, const uint8_t* arena) {
  const TensorInfo& ti = m.tensor(size_t(t));
  return ti.data ? static_cast<const void*>(ti.data) : static_cast<const void*>(arena + ti.arena_offset);
}
inline const float* fptr(const ModelBase& m, int16_t t, const uint8_t* arena) {
  return static_cast<const float*>(ptr(m, t, arena));
}
inline const int8_t* i8ptr(const ModelBase& m, int16_t t, const uint8_t* arena) {
  return static_cast<const int8_t*>(ptr(m, t, arena));
}
inline void* out_ptr(const ModelBase& m, const Step& s, uint8_t* arena) {
  return arena + m.tensor(size_t(s.out)).arena_offset;
}

void pad_dims(const TensorInfo& t, int32_t* dims) {
  const int pad = kernels::kBroadcastRank - t.rank;
  for (int d = 0; d < kernels::kBroadcastRank; ++d) dims[d] = d < pad ? 1 : t.dims[d - pad];
}

}  // namespace

void run_fc_f32(const ModelBase& m, const Step& s, uint8_t* arena) {
  kernels::fully_connected_f32(fptr(m, s.a, arena), fptr(m, s.b, arena), s.c >= 0 ? fptr(m, s.c, arena) : nullptr,
                               static_cast<float*>(out_ptr(m, s, arena)), s.batches, s.in_dim, s.out_dim, s.lo, s.hi);
}

void run_fc_f32_reference(const ModelBase& m, const Step& s, uint8_t* arena) {
  kernels::fully_connected_f32_reference(
      fptr(m, s.a, arena), fptr(m, s.b, arena), s.c >= 0 ? fptr(m, s.c, arena) : nullptr,
      static_cast<float*>(out_ptr(m, s, arena)), s.batches, s.in_dim, s.out_dim, s.lo, s.hi);
}

void run_fc_i8(const ModelBase& m, const Step& s, uint8_t* arena) {
  const uint32_t n = s.per_channel ? uint32_t(s.out_dim) : 1u;
  const int32_t* mult = reinterpret_cast<const int32_t*>(arena + s.persistent);
  const kernels::FcInt8Params p{s.in_offset, s.out_offset, mult, mult + n, s.per_channel, s.qlo, s.qhi};
  kernels::fully_connected_i8(i8ptr(m, s.a, arena), i8ptr(m, s.b, arena),
                              s.c >= 0 ? static_cast<const int32_t*>(ptr(m, s.c, arena)) : nullptr,
                              static_cast<int8_t*>(out_ptr(m, s, arena)), s.batches, s.in_dim, s.out_dim, p);
}

// int8 requantization multipliers, once (TFLite computes them in Prepare).
void init_fc_i8(const ModelBase& m, const Step& s, uint8_t* arena) {
  const TensorInfo& in = m.tensor(size_t(s.a));
  const TensorInfo& w = m.tensor(size_t(s.b));
  const TensorInfo& out = m.tensor(size_t(s.out));
  const uint32_t n = s.per_channel ? uint32_t(s.out_dim) : 1u;
  int32_t* mult = reinterpret_cast<int32_t*>(arena + s.persistent);
  int32_t* shift = mult + n;
  for (uint32_t c = 0; c < n; ++c) {
    const double real = double(in.scale) * double(w.scale_at(c)) / double(out.scale);
    int sh = 0;
    kernels::quantize_multiplier(real, &mult[c], &sh);
    shift[c] = sh;
  }
}

void run_binary_f32(const ModelBase& m, const Step& s, uint8_t* arena) {
  kernels::binary_f32(kernels::BinaryOp(s.binop), fptr(m, s.a, arena), fptr(m, s.b, arena),
                      static_cast<float*>(out_ptr(m, s, arena)), s.n, s.lo, s.hi);
}

void run_binary_broadcast_f32(const ModelBase& m, const Step& s, uint8_t* arena) {
  int32_t da[kernels::kBroadcastRank], db[kernels::kBroadcastRank], dy[kernels::kBroadcastRank];
  pad_dims(m.tensor(size_t(s.a)), da);
  pad_dims(m.tensor(size_t(s.b)), db);
  pad_dims(m.tensor(size_t(s.out)), dy);
  kernels::binary_broadcast_f32(kernels::BinaryOp(s.binop), fptr(m, s.a, arena), da, fptr(m, s.b, arena), db,
                                static_cast<float*>(out_ptr(m, s, arena)), dy, s.lo, s.hi);
}

void run_clamp_f32(const ModelBase& m, const Step& s, uint8_t* arena) {
  kernels::clamp_f32(fptr(m, s.a, arena), static_cast<float*>(out_ptr(m, s, arena)), s.n, s.lo, s.hi);
}
void run_tanh_f32(const ModelBase& m, const Step& s, uint8_t* arena) {
  kernels::tanh_f32(fptr(m, s.a, arena), static_cast<float*>(out_ptr(m, s, arena)), s.n);
}
void run_logistic_f32(const ModelBase& m, const Step& s, uint8_t* arena) {
  kernels::logistic_f32(fptr(m, s.a, arena), static_cast<float*>(out_ptr(m, s, arena)), s.n);
}
void run_copy(const ModelBase& m, const Step& s, uint8_t* arena) {
  memmove(out_ptr(m, s, arena), ptr(m, s.a, arena), s.n);
}
void run_quantize(const ModelBase& m, const Step& s, uint8_t* arena) {
  kernels::quantize_f32_i8(fptr(m, s.a, arena), static_cast<int8_t*>(out_ptr(m, s, arena)), s.n, s.scale, s.zero_point);
}
void run_dequantize(const ModelBase& m, const Step& s, uint8_t* arena) {
  kernels::dequantize_i8_f32(i8ptr(m, s.a, arena), static_cast<float*>(out_ptr(m, s, arena)), s.n, s.scale,
                             s.zero_point);
}

void run_lut_i8(const ModelBase& m, const Step& s, uint8_t* arena) {
  kernels::lut_i8(i8ptr(m, s.a, arena), static_cast<int8_t*>(out_ptr(m, s, arena)), s.n,
                  reinterpret_cast<const int8_t*>(arena + s.persistent));
}
void init_lut_i8(const ModelBase& m, const Step& s, uint8_t* arena) {
  const bool tanh = m.op(size_t(s.op)).op == BuiltinOp::kTanh;
  const TensorInfo& in = m.tensor(size_t(s.a));
  const TensorInfo& out = m.tensor(size_t(s.out));
  kernels::build_lut_i8(tanh ? kernels::LutFunction::kTanh : kernels::LutFunction::kLogistic, in.scale, in.zero_point,
                        out.scale, out.zero_point, reinterpret_cast<int8_t*>(arena + s.persistent));
}

void run_binary_i8(const ModelBase& m, const Step& s, uint8_t* arena) {
  int32_t da[kernels::kBroadcastRank], db[kernels::kBroadcastRank], dy[kernels::kBroadcastRank];
  pad_dims(m.tensor(size_t(s.a)), da);
  pad_dims(m.tensor(size_t(s.b)), db);
  pad_dims(m.tensor(size_t(s.out)), dy);
  kernels::binary_broadcast_i8(i8ptr(m, s.a, arena), da, i8ptr(m, s.b, arena), db,
                               static_cast<int8_t*>(out_ptr(m, s, arena)), dy,
                               *reinterpret_cast<const kernels::BinaryInt8Params*>(arena + s.persistent));
}
void init_binary_i8(const ModelBase& m, const Step& s, uint8_t* arena) {
  const TensorInfo& a = m.tensor(size_t(s.a));
  const TensorInfo& b = m.tensor(size_t(s.b));
  const TensorInfo& out = m.tensor(size_t(s.out));
  kernels::binary_params_i8(kernels::BinaryOp(s.binop), a.scale, a.zero_point, b.scale, b.zero_point, out.scale,
                            out.zero_point, s.qlo, s.qhi,
                            reinterpret_cast<kernels::BinaryInt8Params*>(arena + s.persistent));
}

StepFn step_run_fn(StepKind k) {
  switch (k) {
    case StepKind::kFcF32:
      return run_fc_f32;
    case StepKind::kFcI8:
      return run_fc_i8;
    case StepKind::kBinaryF32:
      return run_binary_f32;
    case StepKind::kBinaryBroadcastF32:
      return run_binary_broadcast_f32;
    case StepKind::kClampF32:
      return run_clamp_f32;
    case StepKind::kTanhF32:
      return run_tanh_f32;
    case StepKind::kLogisticF32:
      return run_logistic_f32;
    case StepKind::kCopy:
      return run_copy;
    case StepKind::kQuantize:
      return run_quantize;
    case StepKind::kDequantize:
      return run_dequantize;
    case StepKind::kLutI8:
      return run_lut_i8;
    case StepKind::kBinaryI8:
      return run_binary_i8;
  }
  return run_copy;
}

StepFn step_init_fn(StepKind k) {
  switch (k) {
    case StepKind::kFcI8:
      return init_fc_i8;
    case StepKind::kLutI8:
      return init_lut_i8;
    case StepKind::kBinaryI8:
      return init_binary_i8;
    default:
      return nullptr;
  }
}

}  // namespace nnfc::nn::detail
