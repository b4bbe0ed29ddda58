// Post-training int8 quantization of a Network, following TFLite's integer scheme, and a reference
// evaluation of the result in TFLite's own integer arithmetic (reference kernels: gemmlowp-style
// fixed-point requantization; TANH/LOGISTIC through a 256-entry table computed in float).
//
// Scheme (what TFLite's converter produces and its int8 kernels expect):
//  - activations: asymmetric int8 per tensor, range [min, max] from the calibration set (widened to
//    include 0): scale = (max - min) / 255, zero_point = round(-128 - min / scale);
//  - weights: symmetric int8 in [-127, 127], one scale per output channel (quantized_dimension 0), or
//    per tensor if asked;
//  - bias: int32, scale = input_scale * weight_scale[channel], zero point 0;
//  - TANH output: scale 1/128, zero point 0; LOGISTIC output: scale 1/256, zero point -128 (fixed by TFLite);
//  - relu/relu6 are fused into FULLY_CONNECTED as a clamp of the int8 output.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "export/network.h"

namespace nnfc::exporter {

struct QParams {
  float scale = 1;
  int32_t zero_point = 0;
};

struct QuantizedLayer {
  int in = 0;
  int out = 0;
  std::vector<int8_t> weights;       // [out][in]
  std::vector<float> weight_scales;  // [out] per channel, or [1] per tensor
  std::vector<int32_t> bias;         // [out], scale input_scale * weight_scale
  Activation act = Activation::None;
  QParams fc_output;                 // FULLY_CONNECTED output (relu/relu6 already applied)
  std::optional<QParams> act_output; // TANH/LOGISTIC output, when act is one of them
  float weight_scale(int row) const { return weight_scales.size() == 1 ? weight_scales[0] : weight_scales[row]; }
  QParams output() const { return act_output ? *act_output : fc_output; }
};

struct QuantizedNetwork {
  QParams input;
  std::vector<QuantizedLayer> layers;
  std::optional<PolicySpec> policy;
  int input_size() const { return layers.empty() ? 0 : layers.front().in; }
  int output_size() const { return layers.empty() ? 0 : layers.back().out; }
  QParams output() const { return layers.back().output(); }
};

struct QuantizeOptions {
  bool per_channel = true;
};

// `calibration`: representative raw inputs (before input normalization), each input_size() long.
// Throws std::invalid_argument on an empty set, a wrong length or a non-finite value.
QuantizedNetwork quantize(const Network& net, std::span<const std::vector<float>> calibration,
                          const QuantizeOptions& options = {});

int8_t quantize_value(float x, QParams q);   // round(x / scale) + zero_point, clamped
float dequantize_value(int8_t q, QParams p);  // (q - zero_point) * scale

// The int8 network on int8 input, as TFLite's reference integer kernels compute it.
std::vector<int8_t> evaluate_int8(const QuantizedNetwork& q, std::span<const int8_t> x);
// Float in, float out: QUANTIZE, the int8 network, DEQUANTIZE.
std::vector<float> evaluate_quantized(const QuantizedNetwork& q, std::span<const float> x);

// TFLite's fixed-point helpers (exposed for tests).
void quantize_multiplier(double m, int32_t* multiplier, int* shift);
int32_t multiply_by_quantized_multiplier(int32_t x, int32_t multiplier, int shift);

}  // namespace nnfc::exporter
