// The `nnfc export` input: a network as a YAML file (JSON is accepted too, as a subset of YAML).
//
//   format: nnfc-weights
//   version: 1
//   input_normalization:        # optional: network input = (x - offset) * scale
//     offset: [0, 0, ...]
//     scale: [1, 1, ...]
//   output_normalization:       # optional: output = y * scale + offset (last layer: activation none)
//     scale: [...]
//     offset: [...]
//   layers:                     # in order; y = act(W x + b)
//     - in: 15
//       out: 64
//       activation: relu        # none | relu | relu6 | tanh | logistic
//       weights: [[...15 values...], ...64 rows...]   # [out][in]
//       bias: [...64 values...]
//   policy:                     # optional, as policy_spec.h: rate_hz, frames, observation, action, thrust
//     rate_hz: 100
//     ...
//
// save_weights writes floats in shortest round-trip form, so load(save(net)) gives the same floats.
#pragma once
#include <string>

#include "export/network.h"

namespace nnfc::exporter {

// Throws std::invalid_argument naming the file, the key and the line on any problem.
Network load_weights(const std::string& path);
Network parse_weights(const std::string& text, const std::string& where);
std::string format_weights(const Network& net);
void save_weights(const std::string& path, const Network& net);

}  // namespace nnfc::exporter
