#include "export/tflite_reader.h"

#include <flatbuffers/flatbuffers.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "tflite_subset_generated.h"

namespace nnfc::exporter {

namespace fb = nnfc::export_fb;

namespace {

[[noreturn]] void bad(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

const fb::Model* verified_model(std::span<const uint8_t> file, const std::string& where) {
  if (file.size() < 8) bad(where, "too short for a .tflite file (" + std::to_string(file.size()) + " bytes)");
  if (!fb::ModelBufferHasIdentifier(file.data()))
    bad(where, "file identifier is not \"TFL3\" (bytes 4..7), not a TensorFlow Lite model");
  flatbuffers::Verifier verifier(file.data(), file.size());
  if (!fb::VerifyModelBuffer(verifier)) bad(where, "FlatBuffer verification failed (truncated or corrupt file)");
  const fb::Model* m = fb::GetModel(file.data());
  if (m->version() != 3) bad(where, "schema version " + std::to_string(m->version()) + " (expected 3)");
  return m;
}

std::span<const uint8_t> buffer_data(const fb::Model* m, uint32_t index, const std::string& where) {
  const auto* buffers = m->buffers();
  if (!buffers || index >= buffers->size())
    bad(where, "buffer index " + std::to_string(index) + " out of range (" +
                   std::to_string(buffers ? buffers->size() : 0) + " buffers)");
  const fb::Buffer* b = buffers->Get(index);
  if (b->offset() > 1)
    bad(where, "buffer " + std::to_string(index) + " is stored outside the FlatBuffer (not supported)");
  if (!b->data()) return {};
  return {b->data()->data(), b->data()->size()};
}

int effective_op(const fb::OperatorCode* c) { return std::max<int>(c->builtin_code(), c->deprecated_builtin_code()); }

struct Graph {
  const fb::Model* model;
  const fb::SubGraph* sg;
  std::string where;

  const fb::Tensor* tensor(int index) const {
    if (index < 0 || !sg->tensors() || static_cast<uint32_t>(index) >= sg->tensors()->size())
      bad(where, "tensor index " + std::to_string(index) + " out of range");
    return sg->tensors()->Get(index);
  }
  std::string tensor_name(int index) const {
    const fb::Tensor* t = tensor(index);
    return "tensor " + std::to_string(index) + (t->name() ? " (" + t->name()->str() + ")" : "");
  }
  std::vector<int> shape(int index) const {
    const fb::Tensor* t = tensor(index);
    std::vector<int> s;
    if (t->shape()) s.assign(t->shape()->begin(), t->shape()->end());
    return s;
  }
  // A constant float32 tensor's values; `count` checks the element count.
  std::vector<float> constant(int index, size_t count) const {
    const fb::Tensor* t = tensor(index);
    if (t->type() != fb::TensorType_FLOAT32)
      bad(where, tensor_name(index) + ": type " + std::to_string(t->type()) + ", only float32 models can be read back");
    const auto data = buffer_data(model, t->buffer(), where);
    if (data.empty()) bad(where, tensor_name(index) + ": expected a constant, it has no data");
    if (data.size() != count * sizeof(float))
      bad(where, tensor_name(index) + ": " + std::to_string(data.size()) + " bytes of data, expected " +
                     std::to_string(count * sizeof(float)));
    std::vector<float> v(count);
    std::memcpy(v.data(), data.data(), data.size());
    return v;
  }
  size_t elements(int index) const {
    size_t n = 1;
    for (int d : shape(index)) {
      if (d <= 0) bad(where, tensor_name(index) + ": dimension " + std::to_string(d) + " not supported");
      n *= static_cast<size_t>(d);
    }
    return n;
  }
};

Activation from_fused(fb::ActivationFunctionType a, const std::string& where) {
  switch (a) {
    case fb::ActivationFunctionType_NONE:
      return Activation::None;
    case fb::ActivationFunctionType_RELU:
      return Activation::Relu;
    case fb::ActivationFunctionType_RELU6:
      return Activation::Relu6;
    case fb::ActivationFunctionType_TANH:
      return Activation::Tanh;
    default:
      bad(where, "fused activation " + std::to_string(a) + " not supported");
  }
}

}  // namespace

std::vector<MetadataEntry> read_metadata(std::span<const uint8_t> file, const std::string& where) {
  const fb::Model* m = verified_model(file, where);
  std::vector<MetadataEntry> out;
  if (!m->metadata()) return out;
  for (const fb::Metadata* md : *m->metadata()) {
    MetadataEntry e;
    e.name = md->name() ? md->name()->str() : "";
    const auto data = buffer_data(m, md->buffer(), where + ": metadata '" + e.name + "'");
    e.data.assign(data.begin(), data.end());
    out.push_back(std::move(e));
  }
  return out;
}

std::optional<std::string> read_metadata_text(std::span<const uint8_t> file, const std::string& name,
                                              const std::string& where) {
  for (const MetadataEntry& e : read_metadata(file, where)) {
    if (e.name != name) continue;
    std::string s(e.data.begin(), e.data.end());
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  return std::nullopt;
}

std::optional<PolicySpec> read_policy_spec(std::span<const uint8_t> file, const std::string& where) {
  const auto text = read_metadata_text(file, kPolicyMetadataName, where);
  if (!text) return std::nullopt;
  return parse_policy_spec(*text, where + ": metadata " + kPolicyMetadataName);
}

GraphSummary summarize_graph(std::span<const uint8_t> file, const std::string& where) {
  const fb::Model* m = verified_model(file, where);
  if (!m->subgraphs() || m->subgraphs()->size() == 0) bad(where, "the model has no subgraph");
  Graph g{m, m->subgraphs()->Get(0), where};
  GraphSummary s;
  const auto* codes = m->operator_codes();
  if (const auto* ops = g.sg->operators())
    for (uint32_t i = 0; i < ops->size(); ++i) {
      if (!codes || ops->Get(i)->opcode_index() >= codes->size())
        bad(where, "operator " + std::to_string(i) + ": opcode index out of range");
      s.ops.push_back(effective_op(codes->Get(ops->Get(i)->opcode_index())));
    }
  auto io = [&g](const flatbuffers::Vector<int32_t>* list, size_t* count, int32_t* type, std::vector<int32_t>* shape) {
    *count = list ? list->size() : 0;
    if (*count == 0) return;
    const fb::Tensor* t = g.tensor(list->Get(0));
    *type = t->type();
    if (t->shape()) shape->assign(t->shape()->begin(), t->shape()->end());
  };
  io(g.sg->inputs(), &s.inputs, &s.input_type, &s.input_shape);
  io(g.sg->outputs(), &s.outputs, &s.output_type, &s.output_shape);
  return s;
}

Network network_from_tflite(std::span<const uint8_t> file, const std::string& where) {
  const fb::Model* m = verified_model(file, where);
  if (!m->subgraphs() || m->subgraphs()->size() != 1) bad(where, "expected exactly one subgraph");
  Graph g{m, m->subgraphs()->Get(0), where};
  if (!g.sg->inputs() || g.sg->inputs()->size() != 1 || !g.sg->outputs() || g.sg->outputs()->size() != 1)
    bad(where, "expected one graph input and one graph output");
  int cur = g.sg->inputs()->Get(0);
  if (g.tensor(cur)->type() != fb::TensorType_FLOAT32) bad(where, "graph input is not float32");
  const size_t n_in = g.elements(cur);

  Network net;
  auto last = [&](const std::string& op) -> DenseLayer& {
    if (net.layers.empty()) bad(where, op + " before the first FULLY_CONNECTED is not supported");
    return net.layers.back();
  };
  const auto* ops = g.sg->operators();
  if (!ops || ops->size() == 0) bad(where, "the graph has no operators");
  const auto* codes = m->operator_codes();
  for (uint32_t i = 0; i < ops->size(); ++i) {
    const fb::Operator* op = ops->Get(i);
    const std::string at = "operator " + std::to_string(i);
    if (!codes || op->opcode_index() >= codes->size()) bad(where, at + ": opcode index out of range");
    const int code = effective_op(codes->Get(op->opcode_index()));
    std::vector<int> in, out;
    if (op->inputs()) in.assign(op->inputs()->begin(), op->inputs()->end());
    if (op->outputs()) out.assign(op->outputs()->begin(), op->outputs()->end());
    if (in.empty() || out.size() != 1) bad(where, at + ": expected inputs and exactly one output");
    if (in[0] != cur) bad(where, at + ": does not consume the previous result (only a chain of layers is supported)");
    const int y = out[0];
    switch (code) {
      case fb::BuiltinOperator_FULLY_CONNECTED: {
        if (in.size() < 2) bad(where, at + ": FULLY_CONNECTED without weights");
        const auto ws = g.shape(in[1]);
        if (ws.size() != 2) bad(where, at + ": weights must be 2-D [out, in]");
        DenseLayer d;
        d.out = ws[0];
        d.in = ws[1];
        const int prev_out = net.layers.empty() ? static_cast<int>(n_in) : net.layers.back().out;
        if (d.in != prev_out)
          bad(where, at + ": weights take " + std::to_string(d.in) + " inputs, the previous result has " +
                         std::to_string(prev_out));
        d.weights = g.constant(in[1], size_t(d.in) * size_t(d.out));
        if (in.size() >= 3 && in[2] >= 0)
          d.bias = g.constant(in[2], size_t(d.out));
        else
          d.bias.assign(d.out, 0.0f);
        if (const auto* o = op->builtin_options_as_FullyConnectedOptions()) {
          if (o->weights_format() != 0) bad(where, at + ": shuffled weights format not supported");
          d.act = from_fused(o->fused_activation_function(), where + ": " + at);
        }
        net.layers.push_back(std::move(d));
        break;
      }
      case fb::BuiltinOperator_ADD:
      case fb::BuiltinOperator_SUB:
      case fb::BuiltinOperator_MUL: {
        const char* name = code == fb::BuiltinOperator_ADD ? "ADD" : code == fb::BuiltinOperator_SUB ? "SUB" : "MUL";
        DenseLayer& d = last(name);
        if (d.act != Activation::None) bad(where, at + std::string(": ") + name + " after an activation not supported");
        if (in.size() != 2) bad(where, at + ": expected two inputs");
        const size_t n = g.elements(in[1]);
        if (n != 1 && n != static_cast<size_t>(d.out))
          bad(where,
              at + ": constant operand has " + std::to_string(n) + " elements, expected 1 or " + std::to_string(d.out));
        const std::vector<float> c = g.constant(in[1], n);
        fb::ActivationFunctionType fused = fb::ActivationFunctionType_NONE;
        if (const auto* o = op->builtin_options_as_AddOptions()) fused = o->fused_activation_function();
        if (const auto* o = op->builtin_options_as_SubOptions()) fused = o->fused_activation_function();
        if (const auto* o = op->builtin_options_as_MulOptions()) fused = o->fused_activation_function();
        for (int r = 0; r < d.out; ++r) {
          const float v = c[n == 1 ? 0 : r];
          if (code == fb::BuiltinOperator_ADD) d.bias[r] += v;
          if (code == fb::BuiltinOperator_SUB) d.bias[r] -= v;
          if (code == fb::BuiltinOperator_MUL) {
            d.bias[r] *= v;
            for (int k = 0; k < d.in; ++k) d.weights[r * d.in + k] *= v;
          }
        }
        d.act = from_fused(fused, where + ": " + at);
        break;
      }
      case fb::BuiltinOperator_RELU:
      case fb::BuiltinOperator_RELU6:
      case fb::BuiltinOperator_TANH:
      case fb::BuiltinOperator_LOGISTIC: {
        DenseLayer& d = last("activation");
        if (d.act != Activation::None) bad(where, at + ": two activations in a row not supported");
        d.act = code == fb::BuiltinOperator_RELU    ? Activation::Relu
                : code == fb::BuiltinOperator_RELU6 ? Activation::Relu6
                : code == fb::BuiltinOperator_TANH  ? Activation::Tanh
                                                    : Activation::Logistic;
        break;
      }
      case fb::BuiltinOperator_RESHAPE:
        if (g.elements(y) != g.elements(cur)) bad(where, at + ": RESHAPE changes the element count");
        break;
      default:
        bad(where, at + ": op code " + std::to_string(code) + " not supported by the dense-network reader");
    }
    cur = y;
  }
  if (cur != g.sg->outputs()->Get(0)) bad(where, "the last operator's result is not the graph output");
  const std::string what = where + ": ";
  try {
    validate(net);
  } catch (const std::invalid_argument& e) {
    bad(where, e.what());
  }
  net.policy = read_policy_spec(file, where);
  return net;
}

std::vector<uint8_t> read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory, not a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::vector<uint8_t> data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw std::runtime_error(path + ": read error");
  return data;
}

void write_file(const std::string& path, std::span<const uint8_t> data) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  f.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  f.close();
  if (!f) throw std::runtime_error(path + ": write error");
}

void write_file(const std::string& path, const std::string& text) {
  write_file(path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

}  // namespace nnfc::exporter
