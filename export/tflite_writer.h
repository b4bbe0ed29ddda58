// Writes .tflite FlatBuffers (schema version 3, identifier "TFL3") that TensorFlow Lite accepts.
//
// float32 model: input [1, in] -> per layer FULLY_CONNECTED(weights [out, in], bias [out], fused
//   NONE/RELU/RELU6) [-> TANH | LOGISTIC] -> output [1, out].
// int8 model (from quantize()): the same layers on int8 tensors. By default the model keeps float
//   input and output (QUANTIZE first, DEQUANTIZE last) so a policy is a drop-in replacement for the
//   float one; with int8_io the graph input and output are the int8 tensors themselves.
// Metadata: "min_runtime_version" (as the TFLite converter writes it) and, when the network has a policy
//   spec, "nnfc_policy" with its JSON (policy_spec.h).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "export/network.h"
#include "export/quantize.h"

namespace nnfc::exporter {

struct WriteOptions {
  std::string description = "nnfc export";
  bool int8_io = false;  // int8 models only: int8 graph input/output instead of float
};

std::vector<uint8_t> write_tflite(const Network& net, const WriteOptions& options = {});
std::vector<uint8_t> write_tflite(const QuantizedNetwork& net, const WriteOptions& options = {});

}  // namespace nnfc::exporter
