// Reading back what matters to export from any .tflite file (host side; the flight-side reader is
// firmware/nn): verified metadata entries, the nnfc policy spec, and the dense network of a float32
// model (FULLY_CONNECTED with or without bias, ADD/SUB/MUL by a constant, RELU/RELU6/TANH/LOGISTIC,
// trivial RESHAPE), e.g. to quantize a policy converted elsewhere.
// Every function verifies the FlatBuffer first and throws std::invalid_argument with a message naming
// the problem (and `where`, usually the file name) on bad input.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "export/network.h"
#include "export/policy_spec.h"

namespace nnfc::exporter {

struct MetadataEntry {
  std::string name;
  std::vector<uint8_t> data;
};

std::vector<MetadataEntry> read_metadata(std::span<const uint8_t> file, const std::string& where = "model");

// The "nnfc_policy" entry parsed, or nullopt if the model has none.
std::optional<PolicySpec> read_policy_spec(std::span<const uint8_t> file, const std::string& where = "model");

// A metadata entry as text (trailing NULs dropped), or nullopt if absent.
std::optional<std::string> read_metadata_text(std::span<const uint8_t> file, const std::string& name,
                                              const std::string& where = "model");

Network network_from_tflite(std::span<const uint8_t> file, const std::string& where = "model");

// The graph's interface and the operators it uses (first subgraph), for checks against what another
// runtime registers.
struct GraphSummary {
  std::vector<int32_t> ops;                   // builtin operator code of each operator, in order
  int32_t input_type = -1, output_type = -1;  // TFLite TensorType codes (0: float32, 9: int8)
  std::vector<int32_t> input_shape, output_shape;
  size_t inputs = 0, outputs = 0;
};
GraphSummary summarize_graph(std::span<const uint8_t> file, const std::string& where = "model");

std::vector<uint8_t> read_file(const std::string& path);  // throws std::runtime_error naming the path
// (a .tflite for the nn engine: read_tflite() in export/tflite_file.h, aligned)
void write_file(const std::string& path, std::span<const uint8_t> data);
void write_file(const std::string& path, const std::string& text);

}  // namespace nnfc::exporter
