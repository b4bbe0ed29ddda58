// Test-only: writes small .tflite files from a plain description, with FlatBuffers' builder and the
// TFLite schema's field ids, so that tests can make exactly the (valid or broken) model they need.
#pragma once
#include <flatbuffers/flatbuffers.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace nnfc::nn::test {

struct TTensor {
  std::vector<int32_t> shape;
  int8_t type = 0;  // TFLite TensorType: 0 float32, 2 int32, 9 int8
  uint32_t buffer = 0;
  std::string name;
  std::vector<float> scale;
  std::vector<int64_t> zero_point;
  int32_t quantized_dimension = 0;
};

struct TOp {
  TOp(int32_t c, std::vector<int32_t> in, std::vector<int32_t> out)
      : code(c), inputs(std::move(in)), outputs(std::move(out)) {}
  int32_t code = 0;  // BuiltinOperator
  std::vector<int32_t> inputs, outputs;
  int32_t version = 1;
  int deprecated_code = -1;  // -1: min(code, 127) as converters write it
  std::string custom;
  uint8_t options_type = 0;  // BuiltinOptions type; 0: none written
  int8_t activation = 0;
  bool keep_num_dims = false;
};

struct TModel {
  std::vector<std::vector<uint8_t>> buffers{{}};  // buffer 0: the empty sentinel
  std::vector<TTensor> tensors;
  std::vector<TOp> ops;
  std::vector<int32_t> inputs, outputs;
  uint32_t version = 3;
  std::vector<std::pair<std::string, uint32_t>> metadata;
  std::string identifier = "TFL3";

  template <typename T>
  uint32_t add_buffer(const std::vector<T>& v) {
    std::vector<uint8_t> b(v.size() * sizeof(T));
    if (!b.empty()) std::memcpy(b.data(), v.data(), b.size());
    buffers.push_back(b);
    return uint32_t(buffers.size() - 1);
  }
  int32_t add_tensor(TTensor t) {
    tensors.push_back(std::move(t));
    return int32_t(tensors.size() - 1);
  }
};

inline flatbuffers::voffset_t field(int id) { return flatbuffers::voffset_t(4 + 2 * id); }

inline std::vector<uint8_t> build(const TModel& m) {
  using namespace flatbuffers;
  FlatBufferBuilder b;
  std::vector<Offset<void>> buffers;
  for (const auto& data : m.buffers) {
    Offset<Vector<uint8_t>> d;
    if (!data.empty()) {
      b.ForceVectorAlignment(data.size(), 1, 16);
      d = b.CreateVector(data);
    }
    auto s = b.StartTable();
    if (!data.empty()) b.AddOffset(field(0), d);
    buffers.push_back(Offset<void>(b.EndTable(s)));
  }
  std::vector<Offset<void>> tensors;
  for (const auto& t : m.tensors) {
    auto shape = b.CreateVector(t.shape);
    auto name = b.CreateString(t.name);
    Offset<void> quant;
    if (!t.scale.empty()) {
      auto sc = b.CreateVector(t.scale);
      auto zp = b.CreateVector(t.zero_point);
      auto s = b.StartTable();
      b.AddOffset(field(2), sc);
      b.AddOffset(field(3), zp);
      b.AddElement<int32_t>(field(6), t.quantized_dimension, 0);
      quant = Offset<void>(b.EndTable(s));
    }
    auto s = b.StartTable();
    b.AddOffset(field(0), shape);
    b.AddElement<int8_t>(field(1), t.type, 0);
    b.AddElement<uint32_t>(field(2), t.buffer, 0);
    b.AddOffset(field(3), name);
    if (!t.scale.empty()) b.AddOffset(field(4), quant);
    tensors.push_back(Offset<void>(b.EndTable(s)));
  }
  std::vector<Offset<void>> codes, ops;
  for (size_t k = 0; k < m.ops.size(); ++k) {
    const TOp& op = m.ops[k];
    Offset<String> custom;
    if (!op.custom.empty()) custom = b.CreateString(op.custom);
    auto s = b.StartTable();
    int dep = op.deprecated_code >= 0 ? op.deprecated_code : (op.code < 127 ? op.code : 127);
    b.AddElement<int8_t>(field(0), int8_t(dep), 0);
    if (!op.custom.empty()) b.AddOffset(field(1), custom);
    b.AddElement<int32_t>(field(2), op.version, 1);
    b.AddElement<int32_t>(field(3), op.code, 0);
    codes.push_back(Offset<void>(b.EndTable(s)));
  }
  for (size_t k = 0; k < m.ops.size(); ++k) {
    const TOp& op = m.ops[k];
    auto in = b.CreateVector(op.inputs);
    auto out = b.CreateVector(op.outputs);
    Offset<void> opts;
    if (op.options_type) {
      auto s = b.StartTable();
      b.AddElement<int8_t>(field(0), op.activation, 0);
      if (op.options_type == 8) b.AddElement<uint8_t>(field(2), op.keep_num_dims, 0);
      opts = Offset<void>(b.EndTable(s));
    }
    auto s = b.StartTable();
    b.AddElement<uint32_t>(field(0), uint32_t(k), 0);
    b.AddOffset(field(1), in);
    b.AddOffset(field(2), out);
    if (op.options_type) {
      b.AddElement<uint8_t>(field(3), op.options_type, 0);
      b.AddOffset(field(4), opts);
    }
    ops.push_back(Offset<void>(b.EndTable(s)));
  }
  auto tv = b.CreateVector(tensors);
  auto iv = b.CreateVector(m.inputs);
  auto ov = b.CreateVector(m.outputs);
  auto opv = b.CreateVector(ops);
  auto s = b.StartTable();
  b.AddOffset(field(0), tv);
  b.AddOffset(field(1), iv);
  b.AddOffset(field(2), ov);
  b.AddOffset(field(3), opv);
  auto sg = Offset<void>(b.EndTable(s));
  std::vector<Offset<void>> md;
  for (const auto& [name, buf] : m.metadata) {
    auto n = b.CreateString(name);
    auto ms = b.StartTable();
    b.AddOffset(field(0), n);
    b.AddElement<uint32_t>(field(1), buf, 0);
    md.push_back(Offset<void>(b.EndTable(ms)));
  }
  auto codes_v = b.CreateVector(codes);
  auto sgs = b.CreateVector(std::vector<Offset<void>>{sg});
  auto bufs = b.CreateVector(buffers);
  auto mdv = b.CreateVector(md);
  auto desc = b.CreateString("nnfc test model");
  auto root = b.StartTable();
  b.AddElement<uint32_t>(field(0), m.version, 0);
  b.AddOffset(field(1), codes_v);
  b.AddOffset(field(2), sgs);
  b.AddOffset(field(3), desc);
  b.AddOffset(field(4), bufs);
  if (!md.empty()) b.AddOffset(field(6), mdv);
  b.Finish(Offset<void>(b.EndTable(root)), m.identifier.c_str());
  return std::vector<uint8_t>(b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize());
}

}  // namespace nnfc::nn::test
