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
//
// Per-input ranges (per_input_range): TFLite gives a tensor one scale, so one int8 input would quantize a
// rotation-matrix entry (|x| <= 1) and a 3 m position error with the same step. Instead the graph first
// multiplies the float input by a constant per-input factor (a float MUL, before QUANTIZE) that maps each
// input's own calibration range onto [-1, 1]; the factor is folded out of the first layer's weights, so the
// network computes the same function, with each input quantized in 1/127 of its own calibration range.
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
  QParams fc_output;                  // FULLY_CONNECTED output (relu/relu6 already applied)
  std::optional<QParams> act_output;  // TANH/LOGISTIC output, when act is one of them
  float weight_scale(int row) const { return weight_scales.size() == 1 ? weight_scales[0] : weight_scales[row]; }
  QParams output() const { return act_output ? *act_output : fc_output; }
};

struct QuantizedNetwork {
  std::vector<DenseLayer> float_layers;  // hybrid models: these run first, in float32
  std::vector<float> input_prescale;     // per-input factor applied in float before QUANTIZE; empty: none
  QParams input;                         // of the first int8 layer's input
  std::vector<QuantizedLayer> layers;
  std::optional<PolicySpec> policy;
  int int8_input_size() const { return layers.empty() ? 0 : layers.front().in; }
  int input_size() const { return !float_layers.empty() ? float_layers.front().in : int8_input_size(); }
  int output_size() const { return layers.empty() ? 0 : layers.back().out; }
  QParams output() const { return layers.back().output(); }
};

// The defaults are TFLite's converter's scheme; `nnfc export --int8` asks for flight_quality().
struct QuantizeOptions {
  bool per_channel = true;
  bool per_input_range = false;  // the MUL before QUANTIZE (above); false: one range for every input
  // The policy's consumer clamps each action to the spec's [min, max] (the firmware and eval do), so a
  // wider calibrated output range only spends int8 steps on values that are clamped away.
  bool clip_output_to_action_range = false;
  // Each FULLY_CONNECTED output's range: from the (1 - q, q) quantiles of its values over the calibration
  // set instead of min/max (1: min/max, as TFLite's converter does).
  double activation_range_quantile = 1;
  // The first float_layers layers stay float32 (a hybrid model: float FULLY_CONNECTED, then QUANTIZE). The
  // first layer sees the raw observation, whose inputs span very different ranges; int8 there costs most.
  int float_layers = 0;

  // What the shipped policies need to hover as smoothly as in float (models/README.md, "int8").
  static QuantizeOptions flight_quality() {
    QuantizeOptions o;
    o.activation_range_quantile = 0.999;
    o.clip_output_to_action_range = true;
    o.float_layers = 1;
    return o;
  }
};

// `calibration`: representative raw inputs (before input normalization), each input_size() long.
// Throws std::invalid_argument on an empty set, a wrong length, a non-finite value or a bad option.
QuantizedNetwork quantize(const Network& net, std::span<const std::vector<float>> calibration,
                          const QuantizeOptions& options = {});

int8_t quantize_value(float x, QParams q);    // round(x / scale) + zero_point, clamped
float dequantize_value(int8_t q, QParams p);  // (q - zero_point) * scale

// The int8 layers on int8 input (int8_input_size() values), as TFLite's reference integer kernels compute it.
std::vector<int8_t> evaluate_int8(const QuantizedNetwork& q, std::span<const int8_t> x);
// Float in, float out: the per-input factor, QUANTIZE, the int8 network, DEQUANTIZE.
std::vector<float> evaluate_quantized(const QuantizedNetwork& q, std::span<const float> x);

// TFLite's fixed-point helpers (exposed for tests).
void quantize_multiplier(double m, int32_t* multiplier, int* shift);
int32_t multiply_by_quantized_multiplier(int32_t x, int32_t multiplier, int shift);

}  // namespace nnfc::exporter
