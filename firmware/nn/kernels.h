// The kernels: small pure functions over flat arrays. Weights are read in place from the model,
// FULLY_CONNECTED weights row-major [out][in] as TFLite stores them. Shapes and parameters were
// checked by Model::open, so kernels do no checking.
//
// Target-specific implementations: the kernels marked [M7] have a Cortex-M7 version in kernels_m7.cpp,
// chosen at compile time by kernels_m7.h (NNFC_NN_KERNELS_M7); the portable ones are in
// kernels_float.cpp (sum from 0 in input order, + bias, clamp). The M7 one starts from the bias and
// uses FMA, so results agree to float rounding, not bit for bit; fully_connected_f32_reference is the
// portable order on every target (bit for bit the same on the host and the M7).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::nn::kernels {

// ---- float32 ----
// [M7] y[b*out+o] = clamp(sum_i x[b*in+i]*w[o*in+i] (+ bias[o]), lo, hi); bias may be nullptr.
void fully_connected_f32(const float* x, const float* w, const float* bias, float* y, int batches, int in_dim,
                         int out_dim, float lo, float hi);
// The same in the portable kernel's order (sum from 0 in input order, then + bias, no fused multiply-add:
// firmware is built with -ffp-contract=off), on every target. For a layer whose result is quantized
// later (an int8 model's float layers): there one rounding step of difference can move a value by a
// whole quantum, so the M7 and its SITL twin must compute it bit for bit alike.
void fully_connected_f32_reference(const float* x, const float* w, const float* bias, float* y, int batches, int in_dim,
                                   int out_dim, float lo, float hi);

enum class BinaryOp : uint8_t { kAdd, kSub, kMul };

// Elementwise, no broadcasting (n elements each); y may alias a or b.
void binary_f32(BinaryOp op, const float* a, const float* b, float* y, size_t n, float lo, float hi);

// General broadcasting, shapes already padded to kBroadcastRank (leading 1s); dims of a and b are
// either equal to y's or 1.
inline constexpr int kBroadcastRank = 6;

// Walks y's elements in order and calls f(k, ia, ib) with the flat indices of the a and b elements that
// broadcast to y[k]; shared by the float and int8 broadcasting kernels.
template <class F>
inline void for_each_broadcast(const int32_t* a_dims, const int32_t* b_dims, const int32_t* y_dims, F&& f) {
  constexpr int R = kBroadcastRank;
  // Strides of a and b per output dimension; 0 where the input dimension is broadcast.
  int32_t sa[R], sb[R];
  int32_t ra = 1, rb = 1;
  for (int d = R - 1; d >= 0; --d) {
    sa[d] = a_dims[d] == 1 ? 0 : ra;
    sb[d] = b_dims[d] == 1 ? 0 : rb;
    ra *= a_dims[d];
    rb *= b_dims[d];
  }
  int32_t idx[R] = {};
  size_t n = 1;
  for (int d = 0; d < R; ++d) n *= size_t(y_dims[d]);
  for (size_t k = 0; k < n; ++k) {
    int32_t ia = 0, ib = 0;
    for (int d = 0; d < R; ++d) {
      ia += idx[d] * sa[d];
      ib += idx[d] * sb[d];
    }
    f(k, ia, ib);
    for (int d = R - 1; d >= 0; --d) {  // odometer increment
      if (++idx[d] < y_dims[d]) break;
      idx[d] = 0;
    }
  }
}
void binary_broadcast_f32(BinaryOp op, const float* a, const int32_t* a_dims, const float* b, const int32_t* b_dims,
                          float* y, const int32_t* y_dims, float lo, float hi);

void clamp_f32(const float* x, float* y, size_t n, float lo, float hi);  // RELU, RELU6, RELU_N1_TO_1
void tanh_f32(const float* x, float* y, size_t n);
void logistic_f32(const float* x, float* y, size_t n);

// ---- int8 (TFLite reference integer arithmetic) ----
// Requantization: x * multiplier * 2^shift in Q31 fixed point, TFLite's rounding.
int32_t saturating_rounding_doubling_high_mul(int32_t a, int32_t b);
int32_t rounding_divide_by_pot(int32_t x, int exponent);
int32_t multiply_by_quantized_multiplier(int32_t x, int32_t multiplier, int shift);
// real_multiplier -> (Q31 multiplier, shift) as TFLite's QuantizeMultiplier (frexp of a double).
void quantize_multiplier(double real_multiplier, int32_t* multiplier, int* shift);

struct FcInt8Params {
  int32_t input_offset;       // -input zero point
  int32_t output_offset;      // +output zero point
  const int32_t* multiplier;  // per output channel (or one entry, per_channel=false)
  const int32_t* shift;
  bool per_channel;
  int32_t act_min, act_max;  // in output quantized units
};
// y[b*out+o] = clamp(requant(sum_i (x+input_offset)*w + bias[o]) + output_offset); weights zero point is 0.
void fully_connected_i8(const int8_t* x, const int8_t* w, const int32_t* bias, int8_t* y, int batches, int in_dim,
                        int out_dim, const FcInt8Params& p);

// int8 ADD / SUB / MUL with broadcasting (dims padded to kBroadcastRank), TFLite's reference integer
// arithmetic. ADD/SUB: inputs rescaled to a common scale with 20 bits of headroom, summed, requantized;
// MUL: product of the offset inputs requantized by in1_scale * in2_scale / out_scale.
struct BinaryInt8Params {
  BinaryOp op;
  int32_t input1_offset, input2_offset, output_offset;
  int32_t input1_multiplier, input2_multiplier, output_multiplier;
  int input1_shift, input2_shift, output_shift;
  int32_t act_min, act_max;
};
void binary_params_i8(BinaryOp op, float in1_scale, int32_t in1_zero_point, float in2_scale, int32_t in2_zero_point,
                      float out_scale, int32_t out_zero_point, int32_t act_min, int32_t act_max, BinaryInt8Params* p);
void binary_broadcast_i8(const int8_t* a, const int32_t* a_dims, const int8_t* b, const int32_t* b_dims, int8_t* y,
                         const int32_t* y_dims, const BinaryInt8Params& p);

// int8 TANH / LOGISTIC as TFLite does them: a table over all 256 inputs, each entry
// clamp(round(f(in_scale * (q - in_zp)) / out_scale) + out_zp), computed in float.
enum class LutFunction : uint8_t { kTanh, kLogistic };
void build_lut_i8(LutFunction f, float in_scale, int32_t in_zero_point, float out_scale, int32_t out_zero_point,
                  int8_t* table);
void lut_i8(const int8_t* x, int8_t* y, size_t n, const int8_t* table);  // y[i] = table[uint8_t(x[i])]

// QUANTIZE float->int8 and DEQUANTIZE int8->float with one scale/zero point.
void quantize_f32_i8(const float* x, int8_t* y, size_t n, float scale, int32_t zero_point);
void dequantize_i8_f32(const int8_t* x, float* y, size_t n, float scale, int32_t zero_point);

}  // namespace nnfc::nn::kernels
