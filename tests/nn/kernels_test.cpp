// Kernels on hand-computed values (TFLite's fixed-point definitions worked out by hand).
#include <gtest/gtest.h>

#include <climits>
#include <cmath>

#include "nn/kernels.h"

namespace nnfc::nn::kernels {
namespace {

TEST(NnFixedPoint, SaturatingRoundingDoublingHighMul) {
  EXPECT_EQ(saturating_rounding_doubling_high_mul(INT32_MIN, INT32_MIN), INT32_MAX);
  EXPECT_EQ(saturating_rounding_doubling_high_mul(1 << 30, 1 << 30), 1 << 29);
  EXPECT_EQ(saturating_rounding_doubling_high_mul(3, 1 << 30), 2);    // 1.5 -> 2
  EXPECT_EQ(saturating_rounding_doubling_high_mul(-3, 1 << 30), -1);  // -1.5 -> -1 (nudge 1 - 2^30)
  EXPECT_EQ(saturating_rounding_doubling_high_mul(-(1 << 30), 1 << 30), -(1 << 29));
}

TEST(NnFixedPoint, RoundingDivideByPowerOfTwo) {
  EXPECT_EQ(rounding_divide_by_pot(5, 1), 3);    // 2.5 -> 3
  EXPECT_EQ(rounding_divide_by_pot(-5, 1), -3);  // -2.5 -> -3
  EXPECT_EQ(rounding_divide_by_pot(-3, 1), -2);  // -1.5 -> -2
  EXPECT_EQ(rounding_divide_by_pot(6, 2), 2);    // 1.5 -> 2
  EXPECT_EQ(rounding_divide_by_pot(5, 2), 1);    // 1.25 -> 1
  EXPECT_EQ(rounding_divide_by_pot(77, 0), 77);
}

TEST(NnFixedPoint, QuantizeMultiplierFromDouble) {
  int32_t m;
  int s;
  quantize_multiplier(0.5, &m, &s);
  EXPECT_EQ(m, 1 << 30);
  EXPECT_EQ(s, 0);
  quantize_multiplier(1.0, &m, &s);
  EXPECT_EQ(m, 1 << 30);
  EXPECT_EQ(s, 1);
  quantize_multiplier(0.75, &m, &s);
  EXPECT_EQ(m, 1610612736);
  EXPECT_EQ(s, 0);
  quantize_multiplier(0.1, &m, &s);  // 0.8 * 2^-3; round(0.8 * 2^31) = 1717986918
  EXPECT_EQ(m, 1717986918);
  EXPECT_EQ(s, -3);
  quantize_multiplier(0.0, &m, &s);
  EXPECT_EQ(m, 0);
  EXPECT_EQ(s, 0);
}

TEST(NnFixedPoint, MultiplyByQuantizedMultiplier) {
  EXPECT_EQ(multiply_by_quantized_multiplier(100, 1 << 30, 0), 50);
  EXPECT_EQ(multiply_by_quantized_multiplier(100, 1 << 30, -1), 25);
  EXPECT_EQ(multiply_by_quantized_multiplier(100, 1 << 30, 1), 100);
  EXPECT_EQ(multiply_by_quantized_multiplier(7, 1 << 30, -1), 2);  // 1.75 -> 2
}

TEST(NnFullyConnected, FloatWithBiasAndClamp) {
  const float x[] = {1, 2, 3, -1, 0, 1};           // 2 batches of 3
  const float w[] = {1, 0, -1, 0.5f, 0.5f, 0.5f};  // [2 out][3 in]
  const float bias[] = {10, -1};
  float y[4];
  fully_connected_f32(x, w, bias, y, 2, 3, 2, -INFINITY, INFINITY);
  EXPECT_FLOAT_EQ(y[0], 1 - 3 + 10.0f);
  EXPECT_FLOAT_EQ(y[1], 3 - 1.0f);
  EXPECT_FLOAT_EQ(y[2], -1 - 1 + 10.0f);
  EXPECT_FLOAT_EQ(y[3], 0 - 1.0f);
  fully_connected_f32(x, w, nullptr, y, 2, 3, 2, 0.0f, 6.0f);  // RELU6, no bias
  EXPECT_FLOAT_EQ(y[0], 0.0f);                                 // -2 -> 0
  EXPECT_FLOAT_EQ(y[1], 3.0f);
  EXPECT_FLOAT_EQ(y[2], 0.0f);  // -2 -> 0
  EXPECT_FLOAT_EQ(y[3], 0.0f);
}

TEST(NnFullyConnected, Int8PerTensorAndPerChannel) {
  const int8_t x[] = {10, -20};
  const int8_t w[] = {1, 2, 3, -4};
  const int32_t bias[] = {5, -6};
  const int32_t mult_t[] = {1 << 30}, shift_t[] = {0};
  int8_t y[2];
  // input offset 0: acc0 = 10 - 40 + 5 = -25 -> x0.5 = -12 (SRDHM rounding) + 3; acc1 = 30 + 80 - 6 = 104 -> 52 + 3
  FcInt8Params p{0, 3, mult_t, shift_t, false, -128, 127};
  fully_connected_i8(x, w, bias, y, 1, 2, 2, p);
  EXPECT_EQ(y[0], -9);
  EXPECT_EQ(y[1], 55);
  // input zero point -1 (offset +1), per channel x0.5 and x0.25: acc0 = 11 - 38 + 5 = -22 -> -11 + 3;
  // acc1 = 33 + 76 - 6 = 103 -> 52 -> 26 + 3
  const int32_t mult_c[] = {1 << 30, 1 << 30}, shift_c[] = {0, -1};
  FcInt8Params q{1, 3, mult_c, shift_c, true, -128, 127};
  fully_connected_i8(x, w, bias, y, 1, 2, 2, q);
  EXPECT_EQ(y[0], -8);
  EXPECT_EQ(y[1], 29);
  q.act_min = 0;  // fused RELU in quantized units
  q.act_max = 20;
  fully_connected_i8(x, w, bias, y, 1, 2, 2, q);
  EXPECT_EQ(y[0], 0);
  EXPECT_EQ(y[1], 20);
}

TEST(NnBinary, BroadcastAddSubMul) {
  const float a[] = {1, 2};        // [2, 1]
  const float b[] = {10, 20, 30};  // [1, 3]
  const int32_t da[] = {1, 1, 1, 1, 2, 1}, db[] = {1, 1, 1, 1, 1, 3}, dy[] = {1, 1, 1, 1, 2, 3};
  float y[6];
  binary_broadcast_f32(BinaryOp::kAdd, a, da, b, db, y, dy, -INFINITY, INFINITY);
  const float add[] = {11, 21, 31, 12, 22, 32};
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(y[i], add[i]);
  binary_broadcast_f32(BinaryOp::kSub, a, da, b, db, y, dy, -INFINITY, INFINITY);
  const float sub[] = {-9, -19, -29, -8, -18, -28};
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(y[i], sub[i]);
  binary_broadcast_f32(BinaryOp::kMul, a, da, b, db, y, dy, 0.0f, 50.0f);
  const float mul[] = {10, 20, 30, 20, 40, 50};
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(y[i], mul[i]);
}

TEST(NnBinary, ElementwiseInPlace) {
  float a[] = {1, -2, 3};
  const float b[] = {1, 1, 1};
  binary_f32(BinaryOp::kSub, a, b, a, 3, 0.0f, INFINITY);  // y aliases a, fused RELU
  EXPECT_FLOAT_EQ(a[0], 0.0f);
  EXPECT_FLOAT_EQ(a[1], 0.0f);
  EXPECT_FLOAT_EQ(a[2], 2.0f);
}

TEST(NnUnary, ActivationsAgainstLibm) {
  const float x[] = {-20, -1, -0.1f, 0, 0.3f, 2, 20};
  float y[7];
  tanh_f32(x, y, 7);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(y[i], std::tanh(double(x[i])), 1e-6);
  logistic_f32(x, y, 7);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(y[i], 1.0 / (1.0 + std::exp(-double(x[i]))), 1e-6);
  clamp_f32(x, y, 7, 0.0f, 6.0f);
  EXPECT_FLOAT_EQ(y[0], 0.0f);
  EXPECT_FLOAT_EQ(y[4], 0.3f);
  EXPECT_FLOAT_EQ(y[6], 6.0f);
}

TEST(NnQuantization, QuantizeRoundsHalfAwayAndSaturates) {
  const float x[] = {0.5f, -0.5f, 1.26f, 100.0f, -100.0f, 0.25f, -0.25f, NAN};
  int8_t y[8];
  quantize_f32_i8(x, y, 8, 0.5f, 1);
  const int want[] = {2, 0, 4, 127, -128, 2, 0, 1};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(int(y[i]), want[i]) << "x=" << x[i];
}

TEST(NnQuantization, Dequantize) {
  const int8_t x[] = {-128, 0, 127};
  float y[3];
  dequantize_i8_f32(x, y, 3, 0.5f, 1);
  EXPECT_FLOAT_EQ(y[0], -64.5f);
  EXPECT_FLOAT_EQ(y[1], -0.5f);
  EXPECT_FLOAT_EQ(y[2], 63.0f);
}

}  // namespace
}  // namespace nnfc::nn::kernels
