// int8 kernels with TFLite's reference integer arithmetic (bit-exact requantization).
#include <math.h>
#include <stdint.h>

#include "nn/kernels.h"
#include "nn/kernels_m7.h"

namespace nnfc::nn::kernels {

int32_t saturating_rounding_doubling_high_mul(int32_t a, int32_t b) {
  if (a == b && a == INT32_MIN) return INT32_MAX;
  int64_t ab = int64_t(a) * int64_t(b);
  int64_t nudge = ab >= 0 ? (int64_t(1) << 30) : (1 - (int64_t(1) << 30));
  return int32_t((ab + nudge) / (int64_t(1) << 31));
}

int32_t rounding_divide_by_pot(int32_t x, int exponent) {
  const int32_t mask = int32_t((int64_t(1) << exponent) - 1);
  const int32_t remainder = x & mask;
  const int32_t threshold = (mask >> 1) + (x < 0 ? 1 : 0);
  return (x >> exponent) + (remainder > threshold ? 1 : 0);
}

int32_t multiply_by_quantized_multiplier(int32_t x, int32_t multiplier, int shift) {
  const int left = shift > 0 ? shift : 0;
  const int right = shift > 0 ? 0 : -shift;
  // x * 2^left in two's complement (wraps like TFLite's int32 arithmetic, without UB).
  const int32_t shifted = int32_t(uint32_t(x) << left);
  return rounding_divide_by_pot(saturating_rounding_doubling_high_mul(shifted, multiplier), right);
}

void quantize_multiplier(double real_multiplier, int32_t* multiplier, int* shift) {
  if (real_multiplier == 0.0) {
    *multiplier = 0;
    *shift = 0;
    return;
  }
  int e = 0;
  const double q = frexp(real_multiplier, &e);
  int64_t q_fixed = int64_t(round(q * double(int64_t(1) << 31)));
  if (q_fixed == (int64_t(1) << 31)) {
    q_fixed /= 2;
    ++e;
  }
  if (e < -31) {
    e = 0;
    q_fixed = 0;
  }
  if (e > 30) {
    e = 30;
    q_fixed = (int64_t(1) << 31) - 1;
  }
  *multiplier = int32_t(q_fixed);
  *shift = e;
}

void fully_connected_i8(const int8_t* x, const int8_t* w, const int32_t* bias, int8_t* y, int batches, int in_dim,
                        int out_dim, const FcInt8Params& p) {
#if NNFC_NN_KERNELS_M7
  // The DSP-extension kernel (bit-identical); it packs at most 512 inputs and calls back here beyond.
  if (in_dim <= 512) return m7::fully_connected_i8(x, w, bias, y, batches, in_dim, out_dim, p);
#endif
  for (int b = 0; b < batches; ++b) {
    const int8_t* xb = x + b * in_dim;
    int8_t* yb = y + b * out_dim;
    for (int o = 0; o < out_dim; ++o) {
      const int8_t* wo = w + o * in_dim;
      int32_t acc = 0;
      for (int i = 0; i < in_dim; ++i) acc += (int32_t(xb[i]) + p.input_offset) * int32_t(wo[i]);
      if (bias) acc = int32_t(uint32_t(acc) + uint32_t(bias[o]));  // wraps as int32 would, without UB
      const int c = p.per_channel ? o : 0;
      // int64 so that an extreme accumulator cannot overflow when the offset is added
      const int64_t v = int64_t(multiply_by_quantized_multiplier(acc, p.multiplier[c], p.shift[c])) + p.output_offset;
      yb[o] = int8_t(v < p.act_min ? p.act_min : (v > p.act_max ? p.act_max : v));
    }
  }
}

void build_lut_i8(LutFunction f, float in_scale, int32_t in_zero_point, float out_scale, int32_t out_zero_point,
                  int8_t* table) {
  const float inverse = 1.0f / out_scale;
  for (int32_t q = -128; q <= 127; ++q) {
    const float real = in_scale * float(q - in_zero_point);
    const float t = f == LutFunction::kTanh ? tanhf(real) : 1.0f / (1.0f + expf(-real));
    float r = roundf(t * inverse) + float(out_zero_point);
    r = r < -128.0f ? -128.0f : (r > 127.0f ? 127.0f : r);
    table[uint8_t(int8_t(q))] = int8_t(r);
  }
}

void lut_i8(const int8_t* x, int8_t* y, size_t n, const int8_t* table) {
  for (size_t i = 0; i < n; ++i) y[i] = table[uint8_t(x[i])];
}

void binary_params_i8(BinaryOp op, float in1_scale, int32_t in1_zero_point, float in2_scale, int32_t in2_zero_point,
                      float out_scale, int32_t out_zero_point, int32_t act_min, int32_t act_max, BinaryInt8Params* p) {
  *p = BinaryInt8Params{};
  p->op = op;
  p->input1_offset = -in1_zero_point;
  p->input2_offset = -in2_zero_point;
  p->output_offset = out_zero_point;
  p->act_min = act_min;
  p->act_max = act_max;
  if (op == BinaryOp::kMul) {
    quantize_multiplier(double(in1_scale) * double(in2_scale) / double(out_scale), &p->output_multiplier,
                        &p->output_shift);
    return;
  }
  constexpr int kLeftShift = 20;  // TFLite's headroom for int8
  const double twice_max = double(2 * (in1_scale > in2_scale ? in1_scale : in2_scale));
  quantize_multiplier(double(in1_scale) / twice_max, &p->input1_multiplier, &p->input1_shift);
  quantize_multiplier(double(in2_scale) / twice_max, &p->input2_multiplier, &p->input2_shift);
  quantize_multiplier(twice_max / double(float(1 << kLeftShift) * out_scale), &p->output_multiplier, &p->output_shift);
}

namespace {
inline int8_t binary_one_i8(int8_t x1, int8_t x2, const BinaryInt8Params& p) {
  const int32_t v1 = p.input1_offset + x1, v2 = p.input2_offset + x2;
  int64_t raw;
  if (p.op == BinaryOp::kMul) {
    raw = int64_t(multiply_by_quantized_multiplier(v1 * v2, p.output_multiplier, p.output_shift)) + p.output_offset;
  } else {
    const int32_t s1 = multiply_by_quantized_multiplier(v1 * (1 << 20), p.input1_multiplier, p.input1_shift);
    const int32_t s2 = multiply_by_quantized_multiplier(v2 * (1 << 20), p.input2_multiplier, p.input2_shift);
    const int32_t sum = p.op == BinaryOp::kAdd ? s1 + s2 : s1 - s2;
    raw = int64_t(multiply_by_quantized_multiplier(sum, p.output_multiplier, p.output_shift)) + p.output_offset;
  }
  return int8_t(raw < p.act_min ? p.act_min : (raw > p.act_max ? p.act_max : raw));
}
}  // namespace

void binary_broadcast_i8(const int8_t* a, const int32_t* a_dims, const int8_t* b, const int32_t* b_dims, int8_t* y,
                         const int32_t* y_dims, const BinaryInt8Params& p) {
  for_each_broadcast(a_dims, b_dims, y_dims,
                     [&](size_t k, int32_t ia, int32_t ib) { y[k] = binary_one_i8(a[ia], b[ib], p); });
}

}  // namespace nnfc::nn::kernels
