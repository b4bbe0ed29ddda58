// ModelBase::open's second stage: one execution step per operator, its types, shapes and quantization
// checked (nn/README.md), each pointing at its step function; then FULLY_CONNECTED + bias ADD fused.
#include <math.h>

#include "nn/kernels.h"
#include "nn/model_open.h"
#include "nn/steps.h"

namespace nnfc::nn {

namespace {

class StepBuilder {
 public:
  StepBuilder(detail::OpenModel& m, Error* e) : m_(m), e_(e) {}

  bool run() { return build_steps() && fuse(); }

 private:
  Msg ofail(Status s, uint32_t k) { return detail::op_error(e_, s, k, m_.ops[k].op); }

  bool float_range(uint32_t k, Activation a, float* lo, float* hi) {
    switch (a) {
      case Activation::kNone:
        *lo = -INFINITY;
        *hi = INFINITY;
        return true;
      case Activation::kRelu:
        *lo = 0.0f;
        *hi = INFINITY;
        return true;
      case Activation::kReluN1To1:
        *lo = -1.0f;
        *hi = 1.0f;
        return true;
      case Activation::kRelu6:
        *lo = 0.0f;
        *hi = 6.0f;
        return true;
      default:
        return ofail(Status::kUnsupportedOp, k).s("fused activation ").s(activation_name(a)).s(" not supported"), false;
    }
  }

  // TFLite's CalculateActivationRangeQuantized: bounds quantized with the output's parameters,
  // clamped to the int8 range.
  bool int8_range(uint32_t k, Activation a, const TensorInfo& out, int32_t* lo, int32_t* hi) {
    auto quant = [&](float x) -> int32_t {
      float v = roundf(x / out.scale);
      v = v < -1e6f ? -1e6f : v > 1e6f ? 1e6f : v;
      int32_t q = out.zero_point + int32_t(v);
      return q < -128 ? -128 : q > 127 ? 127 : q;
    };
    float flo, fhi;
    if (!float_range(k, a, &flo, &fhi)) return false;
    *lo = -128;
    *hi = 127;
    if (a == Activation::kRelu || a == Activation::kRelu6) *lo = quant(0.0f);
    if (a == Activation::kRelu6) *hi = quant(6.0f);
    if (a == Activation::kReluN1To1) {
      *lo = quant(-1.0f);
      *hi = quant(1.0f);
    }
    return true;
  }

  bool check_type(uint32_t k, int t, TensorType want, const char* role) {
    const TensorInfo& ti = m_.tensors[t];
    if (ti.type != want)
      return ofail(Status::kBadTensor, k)
                 .s(role)
                 .s(" tensor ")
                 .i(t)
                 .s(" is ")
                 .s(tensor_type_name(ti.type))
                 .s(", expected ")
                 .s(tensor_type_name(want)),
             false;
    return true;
  }

  bool check_quant_per_tensor(uint32_t k, int t, const char* role) {
    const TensorInfo& ti = m_.tensors[t];
    if (ti.num_scales != 1)
      return ofail(Status::kBadTensor, k)
                 .s(role)
                 .s(" tensor ")
                 .i(t)
                 .s(" needs per-tensor quantization (has ")
                 .u(ti.num_scales)
                 .s(" scales)"),
             false;
    if (ti.zero_point < -128 || ti.zero_point > 127)
      return ofail(Status::kBadTensor, k)
                 .s(role)
                 .s(" tensor ")
                 .i(t)
                 .s(" zero point ")
                 .i(ti.zero_point)
                 .s(" outside int8"),
             false;
    return true;
  }

  bool build_steps() {
    for (uint32_t k = 0; k < m_.s.num_ops; ++k) {
      const OperatorInfo& op = m_.ops[k];
      detail::Step& s = m_.steps[k];
      s = detail::Step{};
      s.op = int16_t(k);
      s.out = op.output;
      s.a = op.inputs[0];
      const TensorInfo& out = m_.tensors[op.output];
      auto need_inputs = [&](int lo, int hi) {
        if (op.num_inputs < lo || op.num_inputs > hi)
          return ofail(Status::kBadGraph, k)
                     .u(op.num_inputs)
                     .s(" inputs, expected ")
                     .i(lo)
                     .s(lo == hi ? "" : " or more"),
                 false;
        for (int j = 0; j < op.num_inputs; ++j)
          if (op.inputs[j] < 0 && !(op.op == BuiltinOp::kFullyConnected && j == 2))
            return ofail(Status::kBadGraph, k).s("required input ").i(j).s(" absent (-1)"), false;
        return true;
      };
      switch (op.op) {
        case BuiltinOp::kFullyConnected:
          if (!need_inputs(2, 3) || !fully_connected(k, op, s)) return false;
          break;
        case BuiltinOp::kAdd:
        case BuiltinOp::kSub:
        case BuiltinOp::kMul:
          if (!need_inputs(2, 2) || !binary(k, op, s)) return false;
          break;
        case BuiltinOp::kRelu:
        case BuiltinOp::kRelu6:
        case BuiltinOp::kTanh:
        case BuiltinOp::kLogistic: {
          if (!need_inputs(1, 1)) return false;
          if ((op.op == BuiltinOp::kTanh || op.op == BuiltinOp::kLogistic) &&
              m_.tensors[s.a].type == TensorType::kInt8) {
            // int8: TFLite's lookup table over the 256 inputs, computed in float at init.
            if (!check_type(k, s.out, TensorType::kInt8, "output") || !check_quant_per_tensor(k, s.a, "input") ||
                !check_quant_per_tensor(k, s.out, "output") || !same_shape(k, s.a, s.out))
              return false;
            s.kind = detail::StepKind::kLutI8;
            s.n = out.num_elements;
            break;
          }
          if (!check_type(k, s.a, TensorType::kFloat32, "input") ||
              !check_type(k, s.out, TensorType::kFloat32, "output") || !same_shape(k, s.a, s.out))
            return false;
          s.n = out.num_elements;
          if (op.op == BuiltinOp::kRelu) {
            s.kind = detail::StepKind::kClampF32;
            s.lo = 0.0f;
            s.hi = INFINITY;
          }
          if (op.op == BuiltinOp::kRelu6) {
            s.kind = detail::StepKind::kClampF32;
            s.lo = 0.0f;
            s.hi = 6.0f;
          }
          if (op.op == BuiltinOp::kTanh) s.kind = detail::StepKind::kTanhF32;
          if (op.op == BuiltinOp::kLogistic) s.kind = detail::StepKind::kLogisticF32;
          break;
        }
        case BuiltinOp::kReshape: {
          if (!need_inputs(1, 2)) return false;
          const TensorInfo& in = m_.tensors[s.a];
          if (in.type != out.type || in.num_elements != out.num_elements)
            return ofail(Status::kBadTensor, k)
                       .s("input (")
                       .u(in.num_elements)
                       .s(" ")
                       .s(tensor_type_name(in.type))
                       .s(") and output (")
                       .u(out.num_elements)
                       .s(" ")
                       .s(tensor_type_name(out.type))
                       .s(") differ in size or type"),
                   false;
          if (op.num_inputs == 2 && !check_type(k, op.inputs[1], TensorType::kInt32, "shape")) return false;
          s.kind = detail::StepKind::kCopy;
          s.n = out.bytes;
          break;
        }
        case BuiltinOp::kQuantize: {
          if (!need_inputs(1, 1) || !check_type(k, s.a, TensorType::kFloat32, "input") ||
              !check_type(k, s.out, TensorType::kInt8, "output") || !check_quant_per_tensor(k, s.out, "output") ||
              !same_shape(k, s.a, s.out))
            return false;
          s.kind = detail::StepKind::kQuantize;
          s.n = out.num_elements;
          s.scale = out.scale;
          s.zero_point = out.zero_point;
          break;
        }
        case BuiltinOp::kDequantize: {
          if (!need_inputs(1, 1) || !check_type(k, s.a, TensorType::kInt8, "input") ||
              !check_type(k, s.out, TensorType::kFloat32, "output") || !check_quant_per_tensor(k, s.a, "input") ||
              !same_shape(k, s.a, s.out))
            return false;
          s.kind = detail::StepKind::kDequantize;
          s.n = out.num_elements;
          s.scale = m_.tensors[s.a].scale;
          s.zero_point = m_.tensors[s.a].zero_point;
          break;
        }
      }
    }
    m_.s.num_steps = m_.s.num_ops;
    return true;
  }

  bool same_shape(uint32_t k, int a, int b) {
    const TensorInfo& x = m_.tensors[a];
    const TensorInfo& y = m_.tensors[b];
    bool same = x.rank == y.rank;
    for (int d = 0; same && d < x.rank; ++d) same = x.dims[d] == y.dims[d];
    if (!same) return ofail(Status::kBadTensor, k).s("tensors ").i(a).s(" and ").i(b).s(" differ in shape"), false;
    return true;
  }

  bool fully_connected(uint32_t k, const OperatorInfo& op, detail::Step& s) {
    s.b = op.inputs[1];
    s.c = op.num_inputs > 2 ? op.inputs[2] : -1;
    const TensorInfo& in = m_.tensors[s.a];
    const TensorInfo& w = m_.tensors[s.b];
    const TensorInfo& out = m_.tensors[s.out];
    if (!w.is_constant()) return ofail(Status::kBadTensor, k).s("weights tensor ").i(s.b).s(" must be constant"), false;
    if (w.rank != 2)
      return ofail(Status::kBadTensor, k)
                 .s("weights tensor ")
                 .i(s.b)
                 .s(" has rank ")
                 .u(w.rank)
                 .s(", expected 2 [out, in]"),
             false;
    s.out_dim = w.dims[0];
    s.in_dim = w.dims[1];
    if (in.rank < 1 || in.num_elements % uint32_t(s.in_dim) != 0)
      return ofail(Status::kBadTensor, k)
                 .s("input has ")
                 .u(in.num_elements)
                 .s(" elements, not a multiple of the weights' ")
                 .i(s.in_dim),
             false;
    s.batches = int32_t(in.num_elements / uint32_t(s.in_dim));
    bool shape_ok = out.rank >= 1 && out.dims[out.rank - 1] == s.out_dim &&
                    uint64_t(out.num_elements) == uint64_t(s.batches) * uint64_t(s.out_dim);
    if (shape_ok && op.keep_num_dims) {
      shape_ok = out.rank == in.rank && in.dims[in.rank - 1] == s.in_dim;
      for (int d = 0; shape_ok && d + 1 < in.rank; ++d) shape_ok = in.dims[d] == out.dims[d];
    }
    if (!shape_ok)
      return ofail(Status::kBadTensor, k)
                 .s("output tensor ")
                 .i(s.out)
                 .s(" shape does not match ")
                 .i(s.batches)
                 .s(" x ")
                 .i(s.out_dim)
                 .s(op.keep_num_dims ? " (keep_num_dims)" : ""),
             false;
    if (s.c >= 0) {
      const TensorInfo& b = m_.tensors[s.c];
      if (!b.is_constant()) return ofail(Status::kBadTensor, k).s("bias tensor ").i(s.c).s(" must be constant"), false;
      if (b.num_elements != uint32_t(s.out_dim))
        return ofail(Status::kBadTensor, k).s("bias has ").u(b.num_elements).s(" elements, expected ").i(s.out_dim),
               false;
    }
    if (in.type == TensorType::kFloat32) {
      if (!check_type(k, s.b, TensorType::kFloat32, "weights") ||
          !check_type(k, s.out, TensorType::kFloat32, "output") ||
          (s.c >= 0 && !check_type(k, s.c, TensorType::kFloat32, "bias")))
        return false;
      s.kind = detail::StepKind::kFcF32;
      return float_range(k, op.activation, &s.lo, &s.hi);
    }
    if (in.type != TensorType::kInt8)
      return ofail(Status::kBadTensor, k).s("input type ").s(tensor_type_name(in.type)).s(" not supported"), false;
    if (!check_type(k, s.b, TensorType::kInt8, "weights") || !check_type(k, s.out, TensorType::kInt8, "output") ||
        (s.c >= 0 && !check_type(k, s.c, TensorType::kInt32, "bias")) || !check_quant_per_tensor(k, s.a, "input") ||
        !check_quant_per_tensor(k, s.out, "output"))
      return false;
    if (w.num_scales != 1 && !(w.num_scales == uint32_t(s.out_dim) && w.quantized_dimension == 0))
      return ofail(Status::kBadTensor, k)
                 .s("weights need 1 or ")
                 .i(s.out_dim)
                 .s(" scales along dimension 0 (have ")
                 .u(w.num_scales)
                 .s(")"),
             false;
    for (uint32_t c = 0; c < w.num_scales; ++c)
      if (w.zero_point_at(c) != 0) return ofail(Status::kBadTensor, k).s("int8 weights must have zero point 0"), false;
    if (s.in_dim > 65536)  // keeps the int32 accumulator of int8 products from overflowing
      return ofail(Status::kTooLarge, k).s("int8 input depth ").i(s.in_dim).s(" above 65536"), false;
    s.kind = detail::StepKind::kFcI8;
    s.per_channel = w.num_scales > 1;
    s.in_offset = -in.zero_point;
    s.out_offset = out.zero_point;
    return int8_range(k, op.activation, out, &s.qlo, &s.qhi);
  }

  bool binary(uint32_t k, const OperatorInfo& op, detail::Step& s) {
    s.b = op.inputs[1];
    s.binop = uint8_t(op.op == BuiltinOp::kAdd   ? kernels::BinaryOp::kAdd
                      : op.op == BuiltinOp::kSub ? kernels::BinaryOp::kSub
                                                 : kernels::BinaryOp::kMul);
    const TensorInfo& a = m_.tensors[s.a];
    const TensorInfo& b = m_.tensors[s.b];
    const TensorInfo& out = m_.tensors[s.out];
    const bool all_f32 =
        a.type == TensorType::kFloat32 && b.type == TensorType::kFloat32 && out.type == TensorType::kFloat32;
    const bool all_i8 = a.type == TensorType::kInt8 && b.type == TensorType::kInt8 && out.type == TensorType::kInt8;
    if (!all_f32 && !all_i8)
      return ofail(Status::kUnsupportedOp, k)
                 .s("inputs and output must be all float32 or all int8 (have ")
                 .s(tensor_type_name(a.type))
                 .s(", ")
                 .s(tensor_type_name(b.type))
                 .s(" -> ")
                 .s(tensor_type_name(out.type))
                 .s(")"),
             false;
    // Output shape must be the broadcast of the input shapes (aligned at the last dimension).
    int rank = a.rank > b.rank ? a.rank : b.rank;
    bool ok = out.rank == rank;
    for (int d = 0; ok && d < rank; ++d) {
      int32_t da = d < rank - a.rank ? 1 : a.dims[d - (rank - a.rank)];
      int32_t db = d < rank - b.rank ? 1 : b.dims[d - (rank - b.rank)];
      ok = (da == db || da == 1 || db == 1) && out.dims[d] == (da > db ? da : db);
    }
    if (!ok) return ofail(Status::kBadTensor, k).s("output shape is not the broadcast of the input shapes"), false;
    s.n = out.num_elements;
    if (all_i8) {
      if (!check_quant_per_tensor(k, s.a, "input") || !check_quant_per_tensor(k, s.b, "input") ||
          !check_quant_per_tensor(k, s.out, "output"))
        return false;
      s.kind = detail::StepKind::kBinaryI8;
      return int8_range(k, op.activation, out, &s.qlo, &s.qhi);
    }
    s.kind = (a.num_elements == out.num_elements && b.num_elements == out.num_elements)
                 ? detail::StepKind::kBinaryF32
                 : detail::StepKind::kBinaryBroadcastF32;
    return float_range(k, op.activation, &s.lo, &s.hi);
  }

  // FULLY_CONNECTED (float, no bias, no activation) whose only reader is ADD of a constant [out_dim]
  // vector becomes one step: the same arithmetic (bias added after the sum), one pass less.
  bool fuse() {
    int readers[kMaxTensors] = {};
    int16_t reader[kMaxTensors];
    for (size_t t = 0; t < kMaxTensors; ++t) reader[t] = -1;
    for (uint32_t k = 0; k < m_.s.num_ops; ++k)
      for (int j = 0; j < m_.ops[k].num_inputs; ++j)
        if (m_.ops[k].inputs[j] >= 0) {
          ++readers[m_.ops[k].inputs[j]];
          reader[m_.ops[k].inputs[j]] = int16_t(k);
        }
    for (size_t j = 0; j < m_.s.num_outputs; ++j) readers[m_.s.outputs[j]] += 2;
    size_t w = 0;
    bool drop[kMaxOperators] = {};
    for (uint32_t k = 0; k < m_.s.num_ops; ++k) {
      detail::Step& s = m_.steps[k];
      if (s.kind != detail::StepKind::kFcF32 || s.c >= 0 || s.lo != -INFINITY || s.hi != INFINITY) continue;
      if (readers[s.out] != 1) continue;
      int q = reader[s.out];
      detail::Step& add = m_.steps[q];
      if (m_.ops[q].op != BuiltinOp::kAdd || add.kind != detail::StepKind::kBinaryF32) continue;
      int bias = add.a == s.out ? add.b : add.a;
      const TensorInfo& bt = m_.tensors[bias];
      if (!bt.is_constant() || bt.num_elements != uint32_t(s.out_dim) || bt.rank < 1 ||
          bt.dims[bt.rank - 1] != s.out_dim)
        continue;
      if (m_.tensors[add.out].num_elements != m_.tensors[s.out].num_elements) continue;
      s.c = int16_t(bias);
      s.lo = add.lo;
      s.hi = add.hi;
      s.out = add.out;
      s.op = add.op;
      drop[q] = true;
    }
    for (uint32_t k = 0; k < m_.s.num_ops; ++k)
      if (!drop[k]) m_.steps[w++] = m_.steps[k];
    m_.s.num_steps = uint16_t(w);
    // Float FULLY_CONNECTED steps before the last QUANTIZE (an int8 model's float layers, whose results
    // are quantized on the way) run in the portable order on every target: an M7 result one rounding
    // step off its SITL twin's could round to the other quantum there. Steps after it keep the target's
    // fastest kernel (a difference stays one rounding step).
    size_t last_quantize = 0;
    for (size_t k = 0; k < w; ++k)
      if (m_.steps[k].kind == detail::StepKind::kQuantize) last_quantize = k + 1;
    for (size_t k = 0; k < w; ++k) {
      detail::Step& s = m_.steps[k];
      s.run = s.kind == detail::StepKind::kFcF32 && k < last_quantize ? detail::run_fc_f32_reference
                                                                      : detail::step_run_fn(s.kind);
      s.init = detail::step_init_fn(s.kind);
    }
    return true;
  }

  detail::OpenModel& m_;
  Error* e_;
};

}  // namespace

namespace detail {
bool build_steps(OpenModel& m, Error* e) { return StepBuilder(m, e).run(); }
}  // namespace detail

}  // namespace nnfc::nn
