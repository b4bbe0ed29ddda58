// Portable float kernels (the reference for kernels_float_m7.cpp). TFLite's reference arithmetic:
// FULLY_CONNECTED sums from 0 in input order, then adds the bias, then clamps.
#include <math.h>

#include "nn/kernels.h"
#include "nn/kernels_m7.h"

namespace nnfc::nn::kernels {

namespace {
inline float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
}  // namespace

// Four output rows at a time: four independent accumulator chains (each still summed in input
// order, so results are bit-identical to the one-row loop) instead of one latency-bound chain.
void fully_connected_f32_reference(const float* x, const float* w, const float* bias, float* y, int batches, int in_dim,
                                   int out_dim, float lo, float hi) {
  for (int b = 0; b < batches; ++b) {
    const float* xb = x + b * in_dim;
    float* yb = y + b * out_dim;
    int o = 0;
    for (; o + 4 <= out_dim; o += 4) {
      const float* w0 = w + o * in_dim;
      const float* w1 = w0 + in_dim;
      const float* w2 = w1 + in_dim;
      const float* w3 = w2 + in_dim;
      float a0 = 0.0f, a1 = 0.0f, a2 = 0.0f, a3 = 0.0f;
      for (int i = 0; i < in_dim; ++i) {
        const float xi = xb[i];
        a0 += xi * w0[i];
        a1 += xi * w1[i];
        a2 += xi * w2[i];
        a3 += xi * w3[i];
      }
      if (bias) {
        a0 += bias[o];
        a1 += bias[o + 1];
        a2 += bias[o + 2];
        a3 += bias[o + 3];
      }
      yb[o] = clampf(a0, lo, hi);
      yb[o + 1] = clampf(a1, lo, hi);
      yb[o + 2] = clampf(a2, lo, hi);
      yb[o + 3] = clampf(a3, lo, hi);
    }
    for (; o < out_dim; ++o) {
      const float* wo = w + o * in_dim;
      float acc = 0.0f;
      for (int i = 0; i < in_dim; ++i) acc += xb[i] * wo[i];
      if (bias) acc += bias[o];
      yb[o] = clampf(acc, lo, hi);
    }
  }
}

#if !NNFC_NN_KERNELS_M7  // else kernels_m7.cpp defines it
void fully_connected_f32(const float* x, const float* w, const float* bias, float* y, int batches, int in_dim,
                         int out_dim, float lo, float hi) {
  fully_connected_f32_reference(x, w, bias, y, batches, in_dim, out_dim, lo, hi);
}
#endif

void binary_f32(BinaryOp op, const float* a, const float* b, float* y, size_t n, float lo, float hi) {
  switch (op) {
    case BinaryOp::kAdd:
      for (size_t i = 0; i < n; ++i) y[i] = clampf(a[i] + b[i], lo, hi);
      break;
    case BinaryOp::kSub:
      for (size_t i = 0; i < n; ++i) y[i] = clampf(a[i] - b[i], lo, hi);
      break;
    case BinaryOp::kMul:
      for (size_t i = 0; i < n; ++i) y[i] = clampf(a[i] * b[i], lo, hi);
      break;
  }
}

void binary_broadcast_f32(BinaryOp op, const float* a, const int32_t* a_dims, const float* b, const int32_t* b_dims,
                          float* y, const int32_t* y_dims, float lo, float hi) {
  for_each_broadcast(a_dims, b_dims, y_dims, [&](size_t k, int32_t ia, int32_t ib) {
    float v = op == BinaryOp::kAdd ? a[ia] + b[ib] : op == BinaryOp::kSub ? a[ia] - b[ib] : a[ia] * b[ib];
    y[k] = clampf(v, lo, hi);
  });
}

void clamp_f32(const float* x, float* y, size_t n, float lo, float hi) {
  for (size_t i = 0; i < n; ++i) y[i] = clampf(x[i], lo, hi);
}

void tanh_f32(const float* x, float* y, size_t n) {
  for (size_t i = 0; i < n; ++i) y[i] = tanhf(x[i]);
}

void logistic_f32(const float* x, float* y, size_t n) {
  for (size_t i = 0; i < n; ++i) y[i] = 1.0f / (1.0f + expf(-x[i]));
}

void quantize_f32_i8(const float* x, int8_t* y, size_t n, float scale, int32_t zero_point) {
  for (size_t i = 0; i < n; ++i) {
    float q = roundf(x[i] / scale);
    // Clamp before converting: out-of-range float->int conversion is undefined.
    q = q > 1000.0f ? 1000.0f : (q < -1000.0f ? -1000.0f : q);
    if (q != q) q = 0.0f;  // NaN
    int32_t v = int32_t(q) + zero_point;
    y[i] = int8_t(v < -128 ? -128 : (v > 127 ? 127 : v));
  }
}

void dequantize_i8_f32(const int8_t* x, float* y, size_t n, float scale, int32_t zero_point) {
  const double s = double(scale);
  for (size_t i = 0; i < n; ++i) y[i] = float(s * double(int32_t(x[i]) - zero_point));
}

}  // namespace nnfc::nn::kernels
