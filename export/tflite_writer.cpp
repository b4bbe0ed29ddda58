#include "export/tflite_writer.h"

#include <flatbuffers/flatbuffers.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <stdexcept>
#include <utility>

#include "export/policy_spec.h"
#include "tflite_subset_generated.h"

namespace nnfc::exporter {

namespace fb = nnfc::export_fb;

namespace {

// TFLite runtime versions that first ran each (op, version) we write (TFLite's runtime_version table).
const char* min_runtime_for(fb::BuiltinOperator op, int version) {
  switch (op) {
    case fb::BuiltinOperator_FULLY_CONNECTED:
      return version >= 4 ? "1.14.0" : "1.5.0";
    case fb::BuiltinOperator_QUANTIZE:
    case fb::BuiltinOperator_DEQUANTIZE:
    case fb::BuiltinOperator_TANH:
    case fb::BuiltinOperator_LOGISTIC:
      return "1.14.0";
    default:
      return "1.5.0";
  }
}

bool version_less(const std::string& a, const std::string& b) {
  auto parts = [](const std::string& s) {
    std::vector<int> v;
    size_t i = 0;
    while (i <= s.size()) {
      const size_t j = std::min(s.find('.', i), s.size());
      v.push_back(std::stoi(s.substr(i, j - i)));
      i = j + 1;
    }
    return v;
  };
  return parts(a) < parts(b);
}

// Collects tensors, buffers, operator codes and operators, then emits the Model table.
class GraphBuilder {
 public:
  GraphBuilder() { buffers_.push_back(fb::CreateBuffer(fbb_)); }  // buffer 0: the empty sentinel

  uint32_t add_buffer(const void* data, size_t size) {
    fbb_.ForceVectorAlignment(size, 1, 16);  // as TFLite: buffers 16-aligned from the file start
    auto vec = fbb_.CreateVector(static_cast<const uint8_t*>(data), size);
    buffers_.push_back(fb::CreateBuffer(fbb_, vec));
    return static_cast<uint32_t>(buffers_.size() - 1);
  }

  struct Quant {
    std::vector<float> scale;
    std::vector<int64_t> zero_point;
    int32_t dimension = 0;
  };

  int add_tensor(const std::string& name, std::vector<int32_t> shape, fb::TensorType type, uint32_t buffer = 0,
                 const Quant* q = nullptr) {
    flatbuffers::Offset<fb::QuantizationParameters> qp = 0;
    if (q)
      qp = fb::CreateQuantizationParameters(fbb_, 0, 0, fbb_.CreateVector(q->scale), fbb_.CreateVector(q->zero_point),
                                            fb::QuantizationDetails_NONE, 0, q->dimension);
    tensors_.push_back(fb::CreateTensor(fbb_, fbb_.CreateVector(shape), type, buffer, fbb_.CreateString(name), qp));
    return static_cast<int>(tensors_.size() - 1);
  }

  template <typename T>
  int add_constant(const std::string& name, std::vector<int32_t> shape, fb::TensorType type, const std::vector<T>& v,
                   const Quant* q = nullptr) {
    return add_tensor(name, std::move(shape), type, add_buffer(v.data(), v.size() * sizeof(T)), q);
  }

  void add_op(fb::BuiltinOperator op, int version, std::vector<int32_t> inputs, std::vector<int32_t> outputs,
              fb::BuiltinOptions options_type = fb::BuiltinOptions_NONE, flatbuffers::Offset<void> options = 0) {
    const auto key = std::make_pair(static_cast<int>(op), version);
    auto it = opcode_index_.find(key);
    if (it == opcode_index_.end()) {
      // deprecated_builtin_code carries codes below 127 for old readers; builtin_code always.
      const int8_t deprecated = static_cast<int8_t>(std::min<int>(op, 127));
      opcodes_.push_back(fb::CreateOperatorCode(fbb_, deprecated, 0, version, op));
      it = opcode_index_.emplace(key, static_cast<uint32_t>(opcodes_.size() - 1)).first;
      const std::string rt = min_runtime_for(op, version);
      if (version_less(min_runtime_, rt)) min_runtime_ = rt;
    }
    ops_.push_back(fb::CreateOperator(fbb_, it->second, fbb_.CreateVector(inputs), fbb_.CreateVector(outputs),
                                      options_type, options));
  }

  flatbuffers::FlatBufferBuilder& fbb() { return fbb_; }

  std::vector<uint8_t> finish(int input, int output, const std::string& description,
                              const std::optional<PolicySpec>& policy) {
    std::vector<flatbuffers::Offset<fb::Metadata>> metadata;
    // The converter pads the version string with NULs to 16 bytes; readers stop at the first NUL.
    std::vector<uint8_t> rt(16, 0);
    std::memcpy(rt.data(), min_runtime_.data(), std::min<size_t>(min_runtime_.size(), 15));
    const uint32_t rt_buffer = add_buffer(rt.data(), rt.size());
    metadata.push_back(fb::CreateMetadata(fbb_, fbb_.CreateString("min_runtime_version"), rt_buffer));
    if (policy) {
      const std::string json = to_json(*policy);
      const uint32_t b = add_buffer(json.data(), json.size());
      metadata.push_back(fb::CreateMetadata(fbb_, fbb_.CreateString(kPolicyMetadataName), b));
    }
    const std::vector<int32_t> ins{input}, outs{output};
    auto subgraph = fb::CreateSubGraph(fbb_, fbb_.CreateVector(tensors_), fbb_.CreateVector(ins),
                                       fbb_.CreateVector(outs), fbb_.CreateVector(ops_), fbb_.CreateString("main"));
    const std::vector<flatbuffers::Offset<fb::SubGraph>> subgraphs{subgraph};
    auto model =
        fb::CreateModel(fbb_, 3, fbb_.CreateVector(opcodes_), fbb_.CreateVector(subgraphs),
                        fbb_.CreateString(description), fbb_.CreateVector(buffers_), 0, fbb_.CreateVector(metadata));
    fb::FinishModelBuffer(fbb_, model);
    return std::vector<uint8_t>(fbb_.GetBufferPointer(), fbb_.GetBufferPointer() + fbb_.GetSize());
  }

 private:
  flatbuffers::FlatBufferBuilder fbb_{4096};
  std::vector<flatbuffers::Offset<fb::Buffer>> buffers_;
  std::vector<flatbuffers::Offset<fb::Tensor>> tensors_;
  std::vector<flatbuffers::Offset<fb::OperatorCode>> opcodes_;
  std::vector<flatbuffers::Offset<fb::Operator>> ops_;
  std::map<std::pair<int, int>, uint32_t> opcode_index_;
  std::string min_runtime_ = "1.5.0";
};

fb::ActivationFunctionType fused_code(Activation a) {
  switch (a) {
    case Activation::Relu:
      return fb::ActivationFunctionType_RELU;
    case Activation::Relu6:
      return fb::ActivationFunctionType_RELU6;
    default:
      return fb::ActivationFunctionType_NONE;  // tanh/logistic are separate ops
  }
}

flatbuffers::Offset<void> fc_options(GraphBuilder& g, Activation a) {
  return fb::CreateFullyConnectedOptions(g.fbb(), fused_code(a)).Union();
}

std::string layer_name(size_t l, const char* what) { return "layer" + std::to_string(l) + "/" + what; }

// Float FULLY_CONNECTED layers (tanh/logistic as their own ops) from tensor `cur`; returns the last output.
int add_float_layers(GraphBuilder& g, const std::vector<DenseLayer>& layers, int cur) {
  for (size_t l = 0; l < layers.size(); ++l) {
    const DenseLayer& d = layers[l];
    const int w = g.add_constant(layer_name(l, "weights"), {d.out, d.in}, fb::TensorType_FLOAT32, d.weights);
    const int b = g.add_constant(layer_name(l, "bias"), {d.out}, fb::TensorType_FLOAT32, d.bias);
    const int y = g.add_tensor(layer_name(l, "fc"), {1, d.out}, fb::TensorType_FLOAT32);
    g.add_op(fb::BuiltinOperator_FULLY_CONNECTED, 1, {cur, w, b}, {y}, fb::BuiltinOptions_FullyConnectedOptions,
             fc_options(g, d.act));
    cur = y;
    if (d.act == Activation::Tanh || d.act == Activation::Logistic) {
      const int a = g.add_tensor(layer_name(l, activation_name(d.act)), {1, d.out}, fb::TensorType_FLOAT32);
      g.add_op(d.act == Activation::Tanh ? fb::BuiltinOperator_TANH : fb::BuiltinOperator_LOGISTIC, 1, {cur}, {a});
      cur = a;
    }
  }
  return cur;
}

}  // namespace

std::vector<uint8_t> write_tflite(const Network& net_in, const WriteOptions& options) {
  const Network net = fold_normalization(net_in);  // validates
  if (options.int8_io) throw std::invalid_argument("write_tflite: int8_io needs a quantized network");
  GraphBuilder g;
  const int input = g.add_tensor("input", {1, net.input_size()}, fb::TensorType_FLOAT32);
  const int cur = add_float_layers(g, net.layers, input);
  return g.finish(input, cur, options.description, net.policy);
}

std::vector<uint8_t> write_tflite(const QuantizedNetwork& net, const WriteOptions& options) {
  if (net.layers.empty()) throw std::invalid_argument("write_tflite: quantized network has no layers");
  GraphBuilder g;
  using Quant = GraphBuilder::Quant;
  auto act_quant = [](QParams p) { return Quant{{p.scale}, {p.zero_point}, 0}; };
  const Quant in_q = act_quant(net.input);
  int graph_input, cur;
  if (!net.input_prescale.empty() && net.input_prescale.size() != size_t(net.int8_input_size()))
    throw std::invalid_argument("write_tflite: input_prescale has " + std::to_string(net.input_prescale.size()) +
                                " values, the int8 layers take " + std::to_string(net.int8_input_size()));
  if (!net.float_layers.empty() && !net.input_prescale.empty())
    throw std::invalid_argument("write_tflite: a hybrid model's int8 part takes a hidden layer, not per-input ranges");
  if (options.int8_io) {
    if (!net.float_layers.empty())
      throw std::invalid_argument("write_tflite: a hybrid model (float first layers) has float input; no int8 I/O");
    if (!net.input_prescale.empty())
      throw std::invalid_argument(
          "write_tflite: int8 graph input cannot carry per-input ranges (quantize with one input range)");
    graph_input = cur = g.add_tensor("input", {1, net.input_size()}, fb::TensorType_INT8, 0, &in_q);
  } else {
    graph_input = g.add_tensor("input", {1, net.input_size()}, fb::TensorType_FLOAT32);
    int scaled = add_float_layers(g, net.float_layers, graph_input);
    if (!net.input_prescale.empty()) {  // each input onto its own range, before the one QUANTIZE
      const int p =
          g.add_constant("input/range_factor", {1, net.input_size()}, fb::TensorType_FLOAT32, net.input_prescale);
      scaled = g.add_tensor("input/scaled", {1, net.input_size()}, fb::TensorType_FLOAT32);
      g.add_op(fb::BuiltinOperator_MUL, 1, {graph_input, p}, {scaled}, fb::BuiltinOptions_MulOptions,
               fb::CreateMulOptions(g.fbb(), fb::ActivationFunctionType_NONE).Union());
    }
    cur = g.add_tensor(net.float_layers.empty() ? "input/int8" : "hidden/int8", {1, net.int8_input_size()},
                       fb::TensorType_INT8, 0, &in_q);
    g.add_op(fb::BuiltinOperator_QUANTIZE, 1, {scaled}, {cur});
  }
  QParams prev = net.input;
  for (size_t l = 0; l < net.layers.size(); ++l) {
    const QuantizedLayer& d = net.layers[l];
    const size_t index = net.float_layers.size() + l;  // names follow the whole network's layer numbers
    if (d.weights.size() != size_t(d.in) * size_t(d.out) || d.bias.size() != size_t(d.out) ||
        (d.weight_scales.size() != 1 && d.weight_scales.size() != size_t(d.out)))
      throw std::invalid_argument("write_tflite: quantized layer " + std::to_string(l) + " has inconsistent sizes");
    Quant wq, bq;
    for (float s : d.weight_scales) {
      wq.scale.push_back(s);
      wq.zero_point.push_back(0);
      bq.scale.push_back(static_cast<float>(double(prev.scale) * double(s)));
      bq.zero_point.push_back(0);
    }
    const int w = g.add_constant(layer_name(index, "weights"), {d.out, d.in}, fb::TensorType_INT8, d.weights, &wq);
    const int b = g.add_constant(layer_name(index, "bias"), {d.out}, fb::TensorType_INT32, d.bias, &bq);
    const Quant yq = act_quant(d.fc_output);
    const int y = g.add_tensor(layer_name(index, "fc"), {1, d.out}, fb::TensorType_INT8, 0, &yq);
    g.add_op(fb::BuiltinOperator_FULLY_CONNECTED, 4, {cur, w, b}, {y}, fb::BuiltinOptions_FullyConnectedOptions,
             fc_options(g, d.act));
    cur = y;
    if (d.act_output) {
      const Quant aq = act_quant(*d.act_output);
      const int a = g.add_tensor(layer_name(index, activation_name(d.act)), {1, d.out}, fb::TensorType_INT8, 0, &aq);
      g.add_op(d.act == Activation::Tanh ? fb::BuiltinOperator_TANH : fb::BuiltinOperator_LOGISTIC, 2, {cur}, {a});
      cur = a;
    }
    prev = d.output();
  }
  int graph_output = cur;
  if (!options.int8_io) {
    graph_output = g.add_tensor("output", {1, net.output_size()}, fb::TensorType_FLOAT32);
    g.add_op(fb::BuiltinOperator_DEQUANTIZE, 2, {cur}, {graph_output});
  }
  return g.finish(graph_input, graph_output, options.description, net.policy);
}

}  // namespace nnfc::exporter
