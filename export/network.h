// The exporter's in-memory network: a stack of dense layers with activations, plus optional affine
// normalization of the input and output that export folds into the first/last layer. This is what a
// trainer hands over and what the .tflite writer and the weights file read and write.
#pragma once
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "export/policy_spec.h"

namespace nnfc::exporter {

enum class Activation { None, Relu, Relu6, Tanh, Logistic };
const char* activation_name(Activation a);                       // "none", "relu", "relu6", "tanh", "logistic"
std::optional<Activation> parse_activation(std::string_view s);  // inverse of activation_name

struct DenseLayer {
  int in = 0;
  int out = 0;
  std::vector<float> weights;  // row-major [out][in]: y = act(W x + b) (TFLite FULLY_CONNECTED layout)
  std::vector<float> bias;     // [out]
  Activation act = Activation::None;
};

// Elementwise affine map: y = (x - offset) * scale for the input, y = x * scale + offset for the output.
struct Affine {
  std::vector<float> offset;
  std::vector<float> scale;
};

struct Network {
  std::vector<DenseLayer> layers;
  std::optional<Affine> input_norm;   // raw input x -> network input (x - offset) * scale
  std::optional<Affine> output_norm;  // network output y -> y * scale + offset
  std::optional<PolicySpec> policy;   // what the inputs and outputs mean (written as metadata)

  int input_size() const { return layers.empty() ? 0 : layers.front().in; }
  int output_size() const { return layers.empty() ? 0 : layers.back().out; }
};

// Throws std::invalid_argument naming the layer and field if sizes disagree or a value is not finite.
void validate(const Network& net);

// The same function with both normalizations folded into the first/last layer's weights and bias.
// Output normalization needs a last layer without activation (an affine map cannot pass a nonlinearity);
// otherwise this throws std::invalid_argument.
Network fold_normalization(const Network& net);

// Plain double-precision evaluation (normalizations applied), the reference the exported models are
// compared with.
std::vector<double> evaluate(const Network& net, std::span<const float> x);

}  // namespace nnfc::exporter
