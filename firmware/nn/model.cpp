// Model::open: FlatBuffers verification of the TFLite subset we read, semantic checks, the execution
// plan (with FULLY_CONNECTED + bias ADD fusion) and the static arena plan.
#include "nn/model.h"

#include <math.h>
#include <string.h>

#include "nn/flatbuffer.h"
#include "nn/kernels.h"
#include "nn/text.h"

namespace nnfc::nn {

namespace {

// TFLite schema field ids (table fields in declaration order).
namespace f {
constexpr int kModelVersion = 0, kModelOpcodes = 1, kModelSubgraphs = 2, kModelDescription = 3, kModelBuffers = 4,
              kModelMetadataBuffer = 5, kModelMetadata = 6, kModelSignatureDefs = 7;
constexpr int kOpcodeDeprecated = 0, kOpcodeCustom = 1, kOpcodeVersion = 2, kOpcodeBuiltin = 3;
constexpr int kSubgraphTensors = 0, kSubgraphInputs = 1, kSubgraphOutputs = 2, kSubgraphOperators = 3,
              kSubgraphName = 4;
constexpr int kTensorShape = 0, kTensorType = 1, kTensorBuffer = 2, kTensorName = 3, kTensorQuant = 4,
              kTensorIsVariable = 5, kTensorSparsity = 6, kTensorShapeSignature = 7;
constexpr int kQuantMin = 0, kQuantMax = 1, kQuantScale = 2, kQuantZeroPoint = 3, kQuantDetailsType = 4,
              kQuantDim = 6;
constexpr int kOpOpcodeIndex = 0, kOpInputs = 1, kOpOutputs = 2, kOpOptionsType = 3, kOpOptions = 4,
              kOpCustomOptions = 5, kOpMutatingInputs = 7, kOpIntermediates = 8;
constexpr int kBufferData = 0, kBufferOffset = 1, kBufferSize = 2;
constexpr int kMetadataName = 0, kMetadataBuffer = 1;
// FullyConnectedOptions; AddOptions/SubOptions/MulOptions have the activation as field 0 too.
constexpr int kFcActivation = 0, kFcWeightsFormat = 1, kFcKeepNumDims = 2;
constexpr int kBinaryActivation = 0;
}  // namespace f

// BuiltinOptions union type codes of the options we read.
constexpr uint8_t kOptFullyConnected = 8, kOptAdd = 11, kOptReshape = 17, kOptMul = 21, kOptSub = 28;
constexpr int32_t kCustomOp = 32;

struct OpSpec {
  BuiltinOp op;
  int32_t max_version;
  uint8_t options;  // expected BuiltinOptions type (0: any/none)
};
constexpr OpSpec kOpSpecs[] = {
    {BuiltinOp::kAdd, 5, kOptAdd},         {BuiltinOp::kDequantize, 6, 0}, {BuiltinOp::kFullyConnected, 13, kOptFullyConnected},
    {BuiltinOp::kLogistic, 3, 0},          {BuiltinOp::kMul, 7, kOptMul},  {BuiltinOp::kRelu, 3, 0},
    {BuiltinOp::kRelu6, 3, 0},             {BuiltinOp::kReshape, 2, kOptReshape}, {BuiltinOp::kTanh, 3, 0},
    {BuiltinOp::kSub, 5, kOptSub},         {BuiltinOp::kQuantize, 3, 0},
};

const OpSpec* find_spec(int32_t code) {
  for (const auto& s : kOpSpecs)
    if (int32_t(s.op) == code) return &s;
  return nullptr;
}

constexpr uint32_t kMaxElements = 1u << 26;

bool is_known_type(int8_t t) { return t == 0 || t == 2 || t == 9; }

uint32_t align_up(uint64_t v) { return uint32_t((v + kArenaAlign - 1) / kArenaAlign * kArenaAlign); }

}  // namespace

float TensorInfo::scale_at(uint32_t channel) const {
  if (!scales_ || channel >= num_scales) return scale;
  float v;
  memcpy(&v, scales_ + 4 * channel, 4);
  return v;
}

int32_t TensorInfo::zero_point_at(uint32_t channel) const {
  if (!zero_points_ || channel >= num_scales) return zero_point;
  int64_t v;
  memcpy(&v, zero_points_ + 8 * channel, 8);
  return int32_t(v);
}

MetadataInfo ModelBase::metadata(size_t i) const {
  MetadataInfo m;
  if (!s_.ok || i >= s_.num_metadata) return m;
  // Verified by open() (or by the build-time preparation): re-reading cannot fail.
  fb::Reader r(s_.base, uint32_t(s_.size), nullptr);
  fb::Vec v{s_.metadata_vec, s_.num_metadata, true};
  fb::Table t;
  if (!r.elem_table(v, uint32_t(i), &t, "metadata")) return m;
  r.str(t, f::kMetadataName, &m.name, "metadata");
  uint32_t buf = 0;
  r.scalar<uint32_t>(t, f::kMetadataBuffer, 0, &buf, "metadata");
  fb::Vec bv{s_.buffers_vec, s_.num_buffers, true};
  fb::Table bt;
  if (buf < s_.num_buffers && r.elem_table(bv, buf, &bt, "buffer")) {
    fb::Vec data;
    uint64_t off = 0, sz = 0;
    r.scalar<uint64_t>(bt, f::kBufferOffset, 0, &off, "buffer");
    r.scalar<uint64_t>(bt, f::kBufferSize, 0, &sz, "buffer");
    if (off > 1 && off + sz <= s_.size) {
      m.data = s_.base + off;
      m.size = uint32_t(sz);
    } else if (r.vec(bt, f::kBufferData, 1, &data, "buffer") && data.present) {
      m.data = s_.base + data.data;
      m.size = data.len;
    }
  }
  return m;
}

uint64_t ModelBase::macs() const {
  uint64_t m = 0;
  for (size_t i = 0; i < s_.num_steps; ++i) {
    const auto& s = s_.steps[i];
    if (s.kind == detail::StepKind::kFcF32 || s.kind == detail::StepKind::kFcI8)
      m += uint64_t(s.batches) * uint64_t(s.in_dim) * uint64_t(s.out_dim);
  }
  return m;
}

uint64_t ModelBase::parameter_count() const {
  uint64_t n = 0;
  bool counted[kMaxTensors] = {};
  for (size_t i = 0; i < s_.num_ops; ++i) {
    const auto& op = s_.ops[i];
    if (op.op == BuiltinOp::kReshape) continue;  // its shape input is not a parameter
    for (int k = 0; k < op.num_inputs; ++k) {
      int t = op.inputs[k];
      if (t >= 0 && size_t(t) < kMaxTensors && s_.tensors[t].is_constant() && !counted[t]) {
        counted[t] = true;
        n += s_.tensors[t].num_elements;
      }
    }
  }
  return n;
}

class Loader {
 public:
  Loader(ModelBase& m, const uint8_t* p, uint32_t n, Error* e) : m_(m), r_(p, n, e) {}

  bool run() {
    const uint32_t n = r_.size();
    if (n < 8) return r_.fail(Status::kTruncated).s("file is ").u(n).s(" bytes, too short for a FlatBuffer"), false;
    const uint8_t* p = r_.bytes();
    if (memcmp(p + 4, "TFL3", 4) != 0) {
      Msg msg = r_.fail(Status::kBadIdentifier);
      msg.s("file identifier is ");
      print_ident(msg, p + 4);
      msg.s(", expected \"TFL3\" (not a TFLite model)");
      return false;
    }
    fb::Table model;
    uint32_t root = fb::rd32(p);
    if (root >= n) return r_.fail(Status::kTruncated).s("root table offset ").u(root).s(" past end of file (").u(n).s(" bytes)"), false;
    if (!r_.table_at(root, &model, "Model")) return false;
    if (!r_.scalar<uint32_t>(model, f::kModelVersion, 0, &m_.s_.version, "Model")) return false;
    if (m_.s_.version != 3)
      return r_.fail(Status::kUnsupportedVersion).s("schema version ").u(m_.s_.version).s(", expected 3"), false;
    if (!r_.str(model, f::kModelDescription, &m_.s_.description, "Model.description")) return false;
    if (!r_.vec(model, f::kModelOpcodes, 4, &opcodes_, "Model.operator_codes")) return false;
    if (!r_.vec(model, f::kModelBuffers, 4, &buffers_, "Model.buffers")) return false;
    fb::Vec v;
    if (!r_.vec(model, f::kModelMetadataBuffer, 4, &v, "Model.metadata_buffer")) return false;
    if (!r_.vec(model, f::kModelSignatureDefs, 4, &v, "Model.signature_defs")) return false;
    m_.s_.buffers_vec = buffers_.data;
    m_.s_.num_buffers = buffers_.len;
    if (!check_buffers() || !check_opcodes() || !read_metadata(model)) return false;

    fb::Vec subgraphs;
    if (!r_.vec(model, f::kModelSubgraphs, 4, &subgraphs, "Model.subgraphs")) return false;
    if (subgraphs.len != 1)
      return r_.fail(Status::kUnsupportedVersion).s("model has ").u(subgraphs.len).s(" subgraphs, exactly 1 supported"), false;
    fb::Table sg;
    if (!r_.elem_table(subgraphs, 0, &sg, "SubGraph")) return false;
    const char* sg_name;
    if (!r_.str(sg, f::kSubgraphName, &sg_name, "SubGraph.name")) return false;
    return read_tensors(sg) && read_io(sg) && read_operators(sg) && check_order() && build_steps() && fuse() &&
           plan();
  }

 private:
  static void print_ident(Msg& msg, const uint8_t* id) {
    msg.s("\"");
    for (int i = 0; i < 4; ++i) {
      char c = char(id[i]);
      if (c >= 32 && c < 127) {
        char s[2] = {c, 0};
        msg.s(s);
      } else {
        msg.s("\\x");
        const char* hex = "0123456789abcdef";
        char s[3] = {hex[id[i] >> 4], hex[id[i] & 15], 0};
        msg.s(s);
      }
    }
    msg.s("\"");
  }

  bool check_buffers() {
    for (uint32_t i = 0; i < buffers_.len; ++i) {
      fb::Table b;
      fb::Vec data;
      uint64_t off = 0, sz = 0;
      if (!r_.elem_table(buffers_, i, &b, "Buffer")) return false;
      if (!r_.vec(b, f::kBufferData, 1, &data, "Buffer.data")) return false;
      if (!r_.scalar<uint64_t>(b, f::kBufferOffset, 0, &off, "Buffer") ||
          !r_.scalar<uint64_t>(b, f::kBufferSize, 0, &sz, "Buffer"))
        return false;
      if (off > 1 && (off > r_.size() || sz > r_.size() - off))
        return r_.fail(Status::kBadBuffer).s("buffer ").u(i).s(": offset ").u(off).s(" + size ").u(sz).s(" past end of file"), false;
    }
    return true;
  }

  bool check_opcodes() {
    for (uint32_t i = 0; i < opcodes_.len; ++i) {
      fb::Table t;
      const char* custom;
      int8_t dep = 0;
      int32_t ver = 1, code = 0;
      if (!r_.elem_table(opcodes_, i, &t, "OperatorCode") || !r_.str(t, f::kOpcodeCustom, &custom, "OperatorCode") ||
          !r_.scalar<int8_t>(t, f::kOpcodeDeprecated, 0, &dep, "OperatorCode") ||
          !r_.scalar<int32_t>(t, f::kOpcodeVersion, 1, &ver, "OperatorCode") ||
          !r_.scalar<int32_t>(t, f::kOpcodeBuiltin, 0, &code, "OperatorCode"))
        return false;
    }
    return true;
  }

  bool opcode(uint32_t i, int32_t* code, int32_t* version, const char** custom) {
    fb::Table t;
    int8_t dep = 0;
    int32_t builtin = 0;
    if (!r_.elem_table(opcodes_, i, &t, "OperatorCode") || !r_.str(t, f::kOpcodeCustom, custom, "OperatorCode") ||
        !r_.scalar<int8_t>(t, f::kOpcodeDeprecated, 0, &dep, "OperatorCode") ||
        !r_.scalar<int32_t>(t, f::kOpcodeVersion, 1, version, "OperatorCode") ||
        !r_.scalar<int32_t>(t, f::kOpcodeBuiltin, 0, &builtin, "OperatorCode"))
      return false;
    *code = builtin > int32_t(dep) ? builtin : int32_t(dep);
    return true;
  }

  bool read_metadata(const fb::Table& model) {
    fb::Vec md;
    if (!r_.vec(model, f::kModelMetadata, 4, &md, "Model.metadata")) return false;
    for (uint32_t i = 0; i < md.len; ++i) {
      fb::Table t;
      const char* name;
      uint32_t buf = 0;
      if (!r_.elem_table(md, i, &t, "Metadata") || !r_.str(t, f::kMetadataName, &name, "Metadata.name") ||
          !r_.scalar<uint32_t>(t, f::kMetadataBuffer, 0, &buf, "Metadata"))
        return false;
      if (buf >= buffers_.len)
        return r_.fail(Status::kBadBuffer).s("metadata ").name(name).s(": buffer ").u(buf).s(" out of range (").u(buffers_.len).s(" buffers)"), false;
    }
    m_.s_.metadata_vec = md.data;
    m_.s_.num_metadata = md.len;
    return true;
  }

  // Tensor i's data if its buffer holds any.
  bool buffer_data(uint32_t buf, const uint8_t** data, uint32_t* size) {
    fb::Table b;
    fb::Vec v;
    uint64_t off = 0, sz = 0;
    *data = nullptr;
    *size = 0;
    if (!r_.elem_table(buffers_, buf, &b, "Buffer") || !r_.vec(b, f::kBufferData, 1, &v, "Buffer.data") ||
        !r_.scalar<uint64_t>(b, f::kBufferOffset, 0, &off, "Buffer") || !r_.scalar<uint64_t>(b, f::kBufferSize, 0, &sz, "Buffer"))
      return false;
    if (off > 1) {
      *data = r_.bytes() + off;
      *size = uint32_t(sz);
    } else if (v.present && v.len > 0) {
      *data = r_.bytes() + v.data;
      *size = v.len;
    }
    if (*size == 0) *data = nullptr;
    return true;
  }

  Msg tfail(Status s, uint32_t i, const TensorInfo& t) {
    Msg msg = r_.fail(s);
    msg.s("tensor ").u(i).s(" ").name(t.name).s(": ");
    return msg;
  }

  bool read_tensors(const fb::Table& sg) {
    fb::Vec tv;
    if (!r_.vec(sg, f::kSubgraphTensors, 4, &tv, "SubGraph.tensors")) return false;
    if (tv.len > m_.max_tensors_)
      return r_.fail(Status::kTooLarge).s("model has ").u(tv.len).s(" tensors, this model object's capacity is ").u(m_.max_tensors_), false;
    m_.s_.num_tensors = uint16_t(tv.len);
    for (uint32_t i = 0; i < tv.len; ++i) {
      TensorInfo& t = m_.tensors_[i];
      t = TensorInfo{};
      fb::Table tt;
      fb::Vec shape, sig;
      int8_t type = 0;
      uint32_t buf = 0;
      bool is_var = false;
      if (!r_.elem_table(tv, i, &tt, "Tensor") || !r_.str(tt, f::kTensorName, &t.name, "Tensor.name") ||
          !r_.vec(tt, f::kTensorShape, 4, &shape, "Tensor.shape") ||
          !r_.vec(tt, f::kTensorShapeSignature, 4, &sig, "Tensor.shape_signature") ||
          !r_.scalar<int8_t>(tt, f::kTensorType, 0, &type, "Tensor") ||
          !r_.scalar<uint32_t>(tt, f::kTensorBuffer, 0, &buf, "Tensor") ||
          !r_.flag(tt, f::kTensorIsVariable, &is_var, "Tensor"))
        return false;
      uint32_t sparsity = 0;
      if (!r_.ref(tt, f::kTensorSparsity, &sparsity, "Tensor.sparsity")) return false;
      if (sparsity) return tfail(Status::kBadTensor, i, t).s("sparse tensors not supported"), false;
      if (is_var) return tfail(Status::kBadTensor, i, t).s("variable tensors not supported"), false;
      if (!is_known_type(type))
        return tfail(Status::kBadTensor, i, t).s("type ").s(tensor_type_name_code(type)).s(" not supported"), false;
      t.type = TensorType(type);
      if (shape.len > kMaxRank) return tfail(Status::kTooLarge, i, t).s("rank ").u(shape.len).s(" above ").u(kMaxRank), false;
      t.rank = uint8_t(shape.len);
      uint64_t ne = 1;
      t.dims = shape.len ? reinterpret_cast<const int32_t*>(r_.bytes() + shape.data) : nullptr;
      for (uint32_t d = 0; d < shape.len; ++d) {
        int32_t dim = r_.i32_at(shape, d);
        if (dim <= 0) return tfail(Status::kBadTensor, i, t).s("dimension ").u(d).s(" is ").i(dim).s(" (must be >= 1)"), false;
        ne *= uint64_t(dim);
        if (ne > kMaxElements) return tfail(Status::kTooLarge, i, t).s("more than ").u(kMaxElements).s(" elements"), false;
      }
      t.num_elements = uint32_t(ne);
      t.bytes = uint32_t(ne * tensor_type_size(t.type));
      if (buf >= buffers_.len)
        return tfail(Status::kBadBuffer, i, t).s("buffer ").u(buf).s(" out of range (").u(buffers_.len).s(" buffers)"), false;
      uint32_t size = 0;
      if (!buffer_data(buf, &t.data, &size)) return false;
      if (t.data) {
        if (size != t.bytes)
          return tfail(Status::kBadBuffer, i, t).s("buffer ").u(buf).s(" has ").u(size).s(" bytes, shape and type need ").u(t.bytes), false;
        size_t align = tensor_type_size(t.type);
        if (reinterpret_cast<uintptr_t>(t.data) % align != 0)
          return tfail(Status::kMalformed, i, t).s("data misaligned in memory (load the model at a 16-byte aligned address)"), false;
      }
      if (!read_quant(tt, i, t)) return false;
    }
    return true;
  }

  bool read_quant(const fb::Table& tt, uint32_t i, TensorInfo& t) {
    fb::Table q;
    bool present;
    if (!r_.sub_table(tt, f::kTensorQuant, &q, &present, "QuantizationParameters")) return false;
    if (!present) return true;
    fb::Vec mn, mx, sc, zp;
    uint8_t details = 0;
    int32_t qdim = 0;
    if (!r_.vec(q, f::kQuantMin, 4, &mn, "QuantizationParameters.min") ||
        !r_.vec(q, f::kQuantMax, 4, &mx, "QuantizationParameters.max") ||
        !r_.vec(q, f::kQuantScale, 4, &sc, "QuantizationParameters.scale") ||
        !r_.vec(q, f::kQuantZeroPoint, 8, &zp, "QuantizationParameters.zero_point") ||
        !r_.scalar<uint8_t>(q, f::kQuantDetailsType, 0, &details, "QuantizationParameters") ||
        !r_.scalar<int32_t>(q, f::kQuantDim, 0, &qdim, "QuantizationParameters"))
      return false;
    if (details != 0) return tfail(Status::kBadTensor, i, t).s("custom quantization not supported"), false;
    if (sc.len == 0) return true;  // min/max only: not quantized for our purposes
    if (zp.len != 0 && zp.len != sc.len)
      return tfail(Status::kBadTensor, i, t).u(sc.len).s(" scales but ").u(zp.len).s(" zero points"), false;
    if (sc.len > 0xffff) return tfail(Status::kTooLarge, i, t).u(sc.len).s(" scales, above 65535"), false;
    if (sc.len > 1) {
      if (qdim < 0 || qdim >= t.rank || uint32_t(t.dims[qdim]) != sc.len)
        return tfail(Status::kBadTensor, i, t).u(sc.len).s(" scales do not match quantized dimension ").i(qdim), false;
    }
    const uint8_t* p = r_.bytes();
    for (uint32_t k = 0; k < sc.len; ++k) {
      float s;
      memcpy(&s, p + sc.data + 4 * k, 4);
      if (!(s > 0.0f) || !isfinite(s)) return tfail(Status::kBadTensor, i, t).s("quantization scale ").u(k).s(" not a positive finite number"), false;
    }
    for (uint32_t k = 0; k < zp.len; ++k) {
      int64_t z;
      memcpy(&z, p + zp.data + 8 * k, 8);
      if (z < -(int64_t(1) << 31) || z >= (int64_t(1) << 31))
        return tfail(Status::kBadTensor, i, t).s("zero point out of range"), false;
    }
    t.num_scales = uint16_t(sc.len);
    t.quantized_dimension = sc.len > 1 ? uint8_t(qdim) : 0;
    t.scales_ = p + sc.data;
    t.zero_points_ = zp.len ? p + zp.data : nullptr;
    memcpy(&t.scale, t.scales_, 4);
    t.zero_point = t.zero_point_at(0);
    return true;
  }

  bool read_io(const fb::Table& sg) {
    fb::Vec in, out;
    if (!r_.vec(sg, f::kSubgraphInputs, 4, &in, "SubGraph.inputs") || !r_.vec(sg, f::kSubgraphOutputs, 4, &out, "SubGraph.outputs"))
      return false;
    if (in.len < 1 || in.len > kMaxIo || out.len < 1 || out.len > kMaxIo)
      return r_.fail(Status::kBadGraph).s("graph has ").u(in.len).s(" inputs and ").u(out.len).s(" outputs (1 to ").u(kMaxIo).s(" each supported)"), false;
    for (int pass = 0; pass < 2; ++pass) {
      const fb::Vec& v = pass ? out : in;
      int16_t* dst = pass ? m_.s_.outputs : m_.s_.inputs;
      for (uint32_t k = 0; k < v.len; ++k) {
        int32_t t = r_.i32_at(v, k);
        if (t < 0 || uint32_t(t) >= m_.s_.num_tensors)
          return r_.fail(Status::kBadGraph).s(pass ? "graph output " : "graph input ").u(k).s(" is tensor ").i(t).s(", out of range (").u(m_.s_.num_tensors).s(" tensors)"), false;
        if (m_.tensors_[t].is_constant())
          return r_.fail(Status::kBadGraph).s(pass ? "graph output " : "graph input ").u(k).s(" is constant tensor ").i(t), false;
        if (pass == 0)
          for (uint32_t j = 0; j < k; ++j)
            if (dst[j] == t) return r_.fail(Status::kBadGraph).s("tensor ").i(t).s(" listed twice as graph input"), false;
        dst[k] = int16_t(t);
      }
    }
    m_.s_.num_inputs = uint8_t(in.len);
    m_.s_.num_outputs = uint8_t(out.len);
    return true;
  }

  Msg ofail(Status s, uint32_t k) {
    Msg msg = r_.fail(s);
    msg.s("operator ").u(k).s(" (").s(builtin_op_name(int32_t(m_.ops_[k].op))).s("): ");
    return msg;
  }

  bool read_operators(const fb::Table& sg) {
    fb::Vec ov;
    if (!r_.vec(sg, f::kSubgraphOperators, 4, &ov, "SubGraph.operators")) return false;
    if (ov.len > m_.max_ops_)
      return r_.fail(Status::kTooLarge).s("model has ").u(ov.len).s(" operators, this model object's capacity is ").u(m_.max_ops_), false;
    if (ov.len == 0) return r_.fail(Status::kBadGraph).s("model has no operators"), false;
    for (uint32_t k = 0; k < ov.len; ++k) {
      OperatorInfo& op = m_.ops_[k];
      op = OperatorInfo{};
      fb::Table ot;
      uint32_t idx = 0;
      uint8_t opt_type = 0;
      fb::Vec ins, outs, v;
      if (!r_.elem_table(ov, k, &ot, "Operator") || !r_.scalar<uint32_t>(ot, f::kOpOpcodeIndex, 0, &idx, "Operator") ||
          !r_.vec(ot, f::kOpInputs, 4, &ins, "Operator.inputs") || !r_.vec(ot, f::kOpOutputs, 4, &outs, "Operator.outputs") ||
          !r_.scalar<uint8_t>(ot, f::kOpOptionsType, 0, &opt_type, "Operator") ||
          !r_.vec(ot, f::kOpCustomOptions, 1, &v, "Operator.custom_options") ||
          !r_.vec(ot, f::kOpMutatingInputs, 1, &v, "Operator.mutating_variable_inputs") ||
          !r_.vec(ot, f::kOpIntermediates, 4, &v, "Operator.intermediates"))
        return false;
      if (idx >= opcodes_.len)
        return r_.fail(Status::kBadGraph).s("operator ").u(k).s(": opcode_index ").u(idx).s(" out of range (").u(opcodes_.len).s(" operator codes)"), false;
      int32_t code, version;
      const char* custom;
      if (!opcode(idx, &code, &version, &custom)) return false;
      if (code == kCustomOp) return r_.fail(Status::kUnsupportedOp).s("operator ").u(k).s(": custom op ").name(custom).s(" not supported"), false;
      const OpSpec* spec = find_spec(code);
      if (!spec) return r_.fail(Status::kUnsupportedOp).s("operator ").u(k).s(": unsupported op ").s(builtin_op_name(code)), false;
      op.op = spec->op;
      m_.s_.num_ops = uint16_t(k + 1);
      if (version < 1 || version > spec->max_version)
        return ofail(Status::kUnsupportedOp, k).s("version ").i(version).s(" not supported (1 to ").i(spec->max_version).s(")"), false;
      op.version = uint8_t(version);
      if (ins.len > kMaxOpInputs || outs.len != 1)
        return ofail(Status::kBadGraph, k).u(ins.len).s(" inputs and ").u(outs.len).s(" outputs"), false;
      op.num_inputs = uint8_t(ins.len);
      op.num_outputs = 1;
      for (uint32_t j = 0; j <= ins.len; ++j) {
        bool is_out = j == ins.len;
        int32_t t = is_out ? r_.i32_at(outs, 0) : r_.i32_at(ins, j);
        if (t < -1 || t >= int32_t(m_.s_.num_tensors) || (is_out && t < 0))
          return ofail(Status::kBadGraph, k).s(is_out ? "output " : "input ").u(is_out ? 0 : j).s(" is tensor ").i(t).s(", out of range (").u(m_.s_.num_tensors).s(" tensors)"), false;
        if (is_out) op.output = int16_t(t);
        else op.inputs[j] = int16_t(t);
      }
      if (!read_options(ot, k, op, spec, opt_type)) return false;
    }
    return true;
  }

  bool read_options(const fb::Table& ot, uint32_t k, OperatorInfo& op, const OpSpec* spec, uint8_t opt_type) {
    fb::Table opts;
    bool present = false;
    if (!r_.sub_table(ot, f::kOpOptions, &opts, &present, "Operator.builtin_options")) return false;
    if (present && spec->options && opt_type != spec->options)
      return ofail(Status::kMalformed, k).s("builtin_options type ").u(opt_type).s(", expected ").u(spec->options), false;
    if (!present || !spec->options) return true;
    int8_t act = 0;
    if (op.op == BuiltinOp::kFullyConnected) {
      int8_t wf = 0;
      if (!r_.scalar<int8_t>(opts, f::kFcActivation, 0, &act, "FullyConnectedOptions") ||
          !r_.scalar<int8_t>(opts, f::kFcWeightsFormat, 0, &wf, "FullyConnectedOptions") ||
          !r_.flag(opts, f::kFcKeepNumDims, &op.keep_num_dims, "FullyConnectedOptions"))
        return false;
      if (wf != 0) return ofail(Status::kUnsupportedOp, k).s("shuffled weights format not supported"), false;
    } else if (op.op == BuiltinOp::kAdd || op.op == BuiltinOp::kSub || op.op == BuiltinOp::kMul) {
      if (!r_.scalar<int8_t>(opts, f::kBinaryActivation, 0, &act, "options")) return false;
    }
    if (act < 0 || act > 5) return ofail(Status::kMalformed, k).s("fused activation ").i(act).s(" unknown"), false;
    op.activation = Activation(act);
    return true;
  }

  bool check_order() {
    for (size_t t = 0; t < kMaxTensors; ++t) producer_[t] = -1;
    for (uint32_t k = 0; k < m_.s_.num_ops; ++k) {
      int t = m_.ops_[k].output;
      const TensorInfo& ti = m_.tensors_[t];
      if (ti.is_constant()) return ofail(Status::kBadGraph, k).s("writes constant tensor ").i(t), false;
      for (size_t j = 0; j < m_.s_.num_inputs; ++j)
        if (m_.s_.inputs[j] == t) return ofail(Status::kBadGraph, k).s("writes graph input tensor ").i(t), false;
      if (producer_[t] >= 0)
        return ofail(Status::kBadGraph, k).s("tensor ").i(t).s(" already written by operator ").i(producer_[t]), false;
      producer_[t] = int16_t(k);
    }
    for (uint32_t k = 0; k < m_.s_.num_ops; ++k) {
      const OperatorInfo& op = m_.ops_[k];
      for (int j = 0; j < op.num_inputs; ++j) {
        int t = op.inputs[j];
        if (t < 0 || m_.tensors_[t].is_constant() || is_graph_input(t)) continue;
        if (producer_[t] < 0)
          return ofail(Status::kBadGraph, k).s("reads tensor ").i(t).s(" that is neither constant, a graph input, nor written by an operator"), false;
        if (producer_[t] == int16_t(k))
          return ofail(Status::kBadGraph, k).s("cycle: reads its own output tensor ").i(t), false;
        if (producer_[t] > int16_t(k))
          return ofail(Status::kBadGraph, k).s("reads tensor ").i(t).s(" before operator ").i(producer_[t]).s(" writes it (cycle or invalid order)"), false;
      }
    }
    for (size_t j = 0; j < m_.s_.num_outputs; ++j) {
      int t = m_.s_.outputs[j];
      if (producer_[t] < 0 && !is_graph_input(t))
        return r_.fail(Status::kBadGraph).s("graph output ").u(j).s(" (tensor ").i(t).s(") is never written"), false;
    }
    return true;
  }

  bool is_graph_input(int t) const {
    for (size_t j = 0; j < m_.s_.num_inputs; ++j)
      if (m_.s_.inputs[j] == t) return true;
    return false;
  }

  bool float_range(uint32_t k, Activation a, float* lo, float* hi) {
    switch (a) {
      case Activation::kNone: *lo = -INFINITY; *hi = INFINITY; return true;
      case Activation::kRelu: *lo = 0.0f; *hi = INFINITY; return true;
      case Activation::kReluN1To1: *lo = -1.0f; *hi = 1.0f; return true;
      case Activation::kRelu6: *lo = 0.0f; *hi = 6.0f; return true;
      default: return ofail(Status::kUnsupportedOp, k).s("fused activation ").s(activation_name(a)).s(" not supported"), false;
    }
  }

  // TFLite's CalculateActivationRangeQuantized: bounds quantized with the output's parameters,
  // clamped to the int8 range.
  bool int8_range(uint32_t k, Activation a, const TensorInfo& out, int32_t* lo, int32_t* hi) {
    auto quant = [&](float x) -> int32_t {
      float v = roundf(x / out.scale);
      v = v < -1e6f ? -1e6f : v > 1e6f ? 1e6f : v;
      int32_t q = out.zero_point + int32_t(v);
      return q < -128 ? -128 : q > 127 ? 127 : q;
    };
    float flo, fhi;
    if (!float_range(k, a, &flo, &fhi)) return false;
    *lo = -128;
    *hi = 127;
    if (a == Activation::kRelu || a == Activation::kRelu6) *lo = quant(0.0f);
    if (a == Activation::kRelu6) *hi = quant(6.0f);
    if (a == Activation::kReluN1To1) {
      *lo = quant(-1.0f);
      *hi = quant(1.0f);
    }
    return true;
  }

  bool check_type(uint32_t k, int t, TensorType want, const char* role) {
    const TensorInfo& ti = m_.tensors_[t];
    if (ti.type != want)
      return ofail(Status::kBadTensor, k).s(role).s(" tensor ").i(t).s(" is ").s(tensor_type_name(ti.type)).s(", expected ").s(tensor_type_name(want)), false;
    return true;
  }

  bool check_quant_per_tensor(uint32_t k, int t, const char* role) {
    const TensorInfo& ti = m_.tensors_[t];
    if (ti.num_scales != 1)
      return ofail(Status::kBadTensor, k).s(role).s(" tensor ").i(t).s(" needs per-tensor quantization (has ").u(ti.num_scales).s(" scales)"), false;
    if (ti.zero_point < -128 || ti.zero_point > 127)
      return ofail(Status::kBadTensor, k).s(role).s(" tensor ").i(t).s(" zero point ").i(ti.zero_point).s(" outside int8"), false;
    return true;
  }

  bool build_steps() {
    for (uint32_t k = 0; k < m_.s_.num_ops; ++k) {
      const OperatorInfo& op = m_.ops_[k];
      detail::Step& s = m_.steps_[k];
      s = detail::Step{};
      s.op = int16_t(k);
      s.out = op.output;
      s.a = op.inputs[0];
      const TensorInfo& out = m_.tensors_[op.output];
      auto need_inputs = [&](int lo, int hi) {
        if (op.num_inputs < lo || op.num_inputs > hi)
          return ofail(Status::kBadGraph, k).u(op.num_inputs).s(" inputs, expected ").i(lo).s(lo == hi ? "" : " or more"), false;
        for (int j = 0; j < op.num_inputs; ++j)
          if (op.inputs[j] < 0 && !(op.op == BuiltinOp::kFullyConnected && j == 2))
            return ofail(Status::kBadGraph, k).s("required input ").i(j).s(" absent (-1)"), false;
        return true;
      };
      switch (op.op) {
        case BuiltinOp::kFullyConnected:
          if (!need_inputs(2, 3) || !fully_connected(k, op, s)) return false;
          break;
        case BuiltinOp::kAdd:
        case BuiltinOp::kSub:
        case BuiltinOp::kMul:
          if (!need_inputs(2, 2) || !binary(k, op, s)) return false;
          break;
        case BuiltinOp::kRelu:
        case BuiltinOp::kRelu6:
        case BuiltinOp::kTanh:
        case BuiltinOp::kLogistic: {
          if (!need_inputs(1, 1)) return false;
          if ((op.op == BuiltinOp::kTanh || op.op == BuiltinOp::kLogistic) &&
              m_.tensors_[s.a].type == TensorType::kInt8) {
            // int8: TFLite's lookup table over the 256 inputs, computed in float at init.
            if (!check_type(k, s.out, TensorType::kInt8, "output") || !check_quant_per_tensor(k, s.a, "input") ||
                !check_quant_per_tensor(k, s.out, "output") || !same_shape(k, s.a, s.out))
              return false;
            s.kind = detail::StepKind::kLutI8;
            s.n = out.num_elements;
            break;
          }
          if (!check_type(k, s.a, TensorType::kFloat32, "input") ||
              !check_type(k, s.out, TensorType::kFloat32, "output") || !same_shape(k, s.a, s.out))
            return false;
          s.n = out.num_elements;
          if (op.op == BuiltinOp::kRelu) { s.kind = detail::StepKind::kClampF32; s.lo = 0.0f; s.hi = INFINITY; }
          if (op.op == BuiltinOp::kRelu6) { s.kind = detail::StepKind::kClampF32; s.lo = 0.0f; s.hi = 6.0f; }
          if (op.op == BuiltinOp::kTanh) s.kind = detail::StepKind::kTanhF32;
          if (op.op == BuiltinOp::kLogistic) s.kind = detail::StepKind::kLogisticF32;
          break;
        }
        case BuiltinOp::kReshape: {
          if (!need_inputs(1, 2)) return false;
          const TensorInfo& in = m_.tensors_[s.a];
          if (in.type != out.type || in.num_elements != out.num_elements)
            return ofail(Status::kBadTensor, k).s("input (").u(in.num_elements).s(" ").s(tensor_type_name(in.type)).s(") and output (").u(out.num_elements).s(" ").s(tensor_type_name(out.type)).s(") differ in size or type"), false;
          if (op.num_inputs == 2 && !check_type(k, op.inputs[1], TensorType::kInt32, "shape")) return false;
          s.kind = detail::StepKind::kCopy;
          s.n = out.bytes;
          break;
        }
        case BuiltinOp::kQuantize: {
          if (!need_inputs(1, 1) || !check_type(k, s.a, TensorType::kFloat32, "input") ||
              !check_type(k, s.out, TensorType::kInt8, "output") || !check_quant_per_tensor(k, s.out, "output") ||
              !same_shape(k, s.a, s.out))
            return false;
          s.kind = detail::StepKind::kQuantize;
          s.n = out.num_elements;
          s.scale = out.scale;
          s.zero_point = out.zero_point;
          break;
        }
        case BuiltinOp::kDequantize: {
          if (!need_inputs(1, 1) || !check_type(k, s.a, TensorType::kInt8, "input") ||
              !check_type(k, s.out, TensorType::kFloat32, "output") || !check_quant_per_tensor(k, s.a, "input") ||
              !same_shape(k, s.a, s.out))
            return false;
          s.kind = detail::StepKind::kDequantize;
          s.n = out.num_elements;
          s.scale = m_.tensors_[s.a].scale;
          s.zero_point = m_.tensors_[s.a].zero_point;
          break;
        }
      }
    }
    m_.s_.num_steps = m_.s_.num_ops;
    return true;
  }

  bool same_shape(uint32_t k, int a, int b) {
    const TensorInfo& x = m_.tensors_[a];
    const TensorInfo& y = m_.tensors_[b];
    bool same = x.rank == y.rank;
    for (int d = 0; same && d < x.rank; ++d) same = x.dims[d] == y.dims[d];
    if (!same) return ofail(Status::kBadTensor, k).s("tensors ").i(a).s(" and ").i(b).s(" differ in shape"), false;
    return true;
  }

  bool fully_connected(uint32_t k, const OperatorInfo& op, detail::Step& s) {
    s.b = op.inputs[1];
    s.c = op.num_inputs > 2 ? op.inputs[2] : -1;
    const TensorInfo& in = m_.tensors_[s.a];
    const TensorInfo& w = m_.tensors_[s.b];
    const TensorInfo& out = m_.tensors_[s.out];
    if (!w.is_constant()) return ofail(Status::kBadTensor, k).s("weights tensor ").i(s.b).s(" must be constant"), false;
    if (w.rank != 2) return ofail(Status::kBadTensor, k).s("weights tensor ").i(s.b).s(" has rank ").u(w.rank).s(", expected 2 [out, in]"), false;
    s.out_dim = w.dims[0];
    s.in_dim = w.dims[1];
    if (in.rank < 1 || in.num_elements % uint32_t(s.in_dim) != 0)
      return ofail(Status::kBadTensor, k).s("input has ").u(in.num_elements).s(" elements, not a multiple of the weights' ").i(s.in_dim), false;
    s.batches = int32_t(in.num_elements / uint32_t(s.in_dim));
    bool shape_ok = out.rank >= 1 && out.dims[out.rank - 1] == s.out_dim &&
                    uint64_t(out.num_elements) == uint64_t(s.batches) * uint64_t(s.out_dim);
    if (shape_ok && op.keep_num_dims) {
      shape_ok = out.rank == in.rank && in.dims[in.rank - 1] == s.in_dim;
      for (int d = 0; shape_ok && d + 1 < in.rank; ++d) shape_ok = in.dims[d] == out.dims[d];
    }
    if (!shape_ok)
      return ofail(Status::kBadTensor, k).s("output tensor ").i(s.out).s(" shape does not match ").i(s.batches).s(" x ").i(s.out_dim).s(op.keep_num_dims ? " (keep_num_dims)" : ""), false;
    if (s.c >= 0) {
      const TensorInfo& b = m_.tensors_[s.c];
      if (!b.is_constant()) return ofail(Status::kBadTensor, k).s("bias tensor ").i(s.c).s(" must be constant"), false;
      if (b.num_elements != uint32_t(s.out_dim))
        return ofail(Status::kBadTensor, k).s("bias has ").u(b.num_elements).s(" elements, expected ").i(s.out_dim), false;
    }
    if (in.type == TensorType::kFloat32) {
      if (!check_type(k, s.b, TensorType::kFloat32, "weights") || !check_type(k, s.out, TensorType::kFloat32, "output") ||
          (s.c >= 0 && !check_type(k, s.c, TensorType::kFloat32, "bias")))
        return false;
      s.kind = detail::StepKind::kFcF32;
      return float_range(k, op.activation, &s.lo, &s.hi);
    }
    if (in.type != TensorType::kInt8)
      return ofail(Status::kBadTensor, k).s("input type ").s(tensor_type_name(in.type)).s(" not supported"), false;
    if (!check_type(k, s.b, TensorType::kInt8, "weights") || !check_type(k, s.out, TensorType::kInt8, "output") ||
        (s.c >= 0 && !check_type(k, s.c, TensorType::kInt32, "bias")) || !check_quant_per_tensor(k, s.a, "input") ||
        !check_quant_per_tensor(k, s.out, "output"))
      return false;
    if (w.num_scales != 1 && !(w.num_scales == uint32_t(s.out_dim) && w.quantized_dimension == 0))
      return ofail(Status::kBadTensor, k).s("weights need 1 or ").i(s.out_dim).s(" scales along dimension 0 (have ").u(w.num_scales).s(")"), false;
    for (uint32_t c = 0; c < w.num_scales; ++c)
      if (w.zero_point_at(c) != 0) return ofail(Status::kBadTensor, k).s("int8 weights must have zero point 0"), false;
    if (s.in_dim > 65536)  // keeps the int32 accumulator of int8 products from overflowing
      return ofail(Status::kTooLarge, k).s("int8 input depth ").i(s.in_dim).s(" above 65536"), false;
    s.kind = detail::StepKind::kFcI8;
    s.per_channel = w.num_scales > 1;
    s.in_offset = -in.zero_point;
    s.out_offset = out.zero_point;
    return int8_range(k, op.activation, out, &s.qlo, &s.qhi);
  }

  bool binary(uint32_t k, const OperatorInfo& op, detail::Step& s) {
    s.b = op.inputs[1];
    s.binop = uint8_t(op.op == BuiltinOp::kAdd ? kernels::BinaryOp::kAdd
                      : op.op == BuiltinOp::kSub ? kernels::BinaryOp::kSub
                                                 : kernels::BinaryOp::kMul);
    const TensorInfo& a = m_.tensors_[s.a];
    const TensorInfo& b = m_.tensors_[s.b];
    const TensorInfo& out = m_.tensors_[s.out];
    const bool all_f32 = a.type == TensorType::kFloat32 && b.type == TensorType::kFloat32 && out.type == TensorType::kFloat32;
    const bool all_i8 = a.type == TensorType::kInt8 && b.type == TensorType::kInt8 && out.type == TensorType::kInt8;
    if (!all_f32 && !all_i8)
      return ofail(Status::kUnsupportedOp, k).s("inputs and output must be all float32 or all int8 (have ").s(tensor_type_name(a.type)).s(", ").s(tensor_type_name(b.type)).s(" -> ").s(tensor_type_name(out.type)).s(")"), false;
    // Output shape must be the broadcast of the input shapes (aligned at the last dimension).
    int rank = a.rank > b.rank ? a.rank : b.rank;
    bool ok = out.rank == rank;
    for (int d = 0; ok && d < rank; ++d) {
      int32_t da = d < rank - a.rank ? 1 : a.dims[d - (rank - a.rank)];
      int32_t db = d < rank - b.rank ? 1 : b.dims[d - (rank - b.rank)];
      ok = (da == db || da == 1 || db == 1) && out.dims[d] == (da > db ? da : db);
    }
    if (!ok) return ofail(Status::kBadTensor, k).s("output shape is not the broadcast of the input shapes"), false;
    s.n = out.num_elements;
    if (all_i8) {
      if (!check_quant_per_tensor(k, s.a, "input") || !check_quant_per_tensor(k, s.b, "input") ||
          !check_quant_per_tensor(k, s.out, "output"))
        return false;
      s.kind = detail::StepKind::kBinaryI8;
      return int8_range(k, op.activation, out, &s.qlo, &s.qhi);
    }
    s.kind = (a.num_elements == out.num_elements && b.num_elements == out.num_elements) ? detail::StepKind::kBinaryF32
                                                                                         : detail::StepKind::kBinaryBroadcastF32;
    return float_range(k, op.activation, &s.lo, &s.hi);
  }

  // FULLY_CONNECTED (float, no bias, no activation) whose only reader is ADD of a constant [out_dim]
  // vector becomes one step: the same arithmetic (bias added after the sum), one pass less.
  bool fuse() {
    int readers[kMaxTensors] = {};
    int16_t reader[kMaxTensors];
    for (size_t t = 0; t < kMaxTensors; ++t) reader[t] = -1;
    for (uint32_t k = 0; k < m_.s_.num_ops; ++k)
      for (int j = 0; j < m_.ops_[k].num_inputs; ++j)
        if (m_.ops_[k].inputs[j] >= 0) {
          ++readers[m_.ops_[k].inputs[j]];
          reader[m_.ops_[k].inputs[j]] = int16_t(k);
        }
    for (size_t j = 0; j < m_.s_.num_outputs; ++j) readers[m_.s_.outputs[j]] += 2;
    size_t w = 0;
    bool drop[kMaxOperators] = {};
    for (uint32_t k = 0; k < m_.s_.num_ops; ++k) {
      detail::Step& s = m_.steps_[k];
      if (s.kind != detail::StepKind::kFcF32 || s.c >= 0 || s.lo != -INFINITY || s.hi != INFINITY) continue;
      if (readers[s.out] != 1) continue;
      int q = reader[s.out];
      detail::Step& add = m_.steps_[q];
      if (m_.ops_[q].op != BuiltinOp::kAdd || add.kind != detail::StepKind::kBinaryF32) continue;
      int bias = add.a == s.out ? add.b : add.a;
      const TensorInfo& bt = m_.tensors_[bias];
      if (!bt.is_constant() || bt.num_elements != uint32_t(s.out_dim) || bt.rank < 1 || bt.dims[bt.rank - 1] != s.out_dim)
        continue;
      if (m_.tensors_[add.out].num_elements != m_.tensors_[s.out].num_elements) continue;
      s.c = int16_t(bias);
      s.lo = add.lo;
      s.hi = add.hi;
      s.out = add.out;
      s.op = add.op;
      drop[q] = true;
    }
    for (uint32_t k = 0; k < m_.s_.num_ops; ++k)
      if (!drop[k]) m_.steps_[w++] = m_.steps_[k];
    m_.s_.num_steps = uint16_t(w);
    for (size_t k = 0; k < w; ++k) {
      m_.steps_[k].run = detail::step_run_fn(m_.steps_[k].kind);
      m_.steps_[k].init = detail::step_init_fn(m_.steps_[k].kind);
    }
    return true;
  }

  // Greedy static plan: largest tensors first, each at the lowest 16-aligned offset that does not
  // overlap a placed tensor whose lifetime (first write .. last read, in steps) intersects its own.
  bool plan() {
    constexpr int kEnd = 1 << 30;
    int first[kMaxTensors], last[kMaxTensors];
    bool used[kMaxTensors] = {};
    for (size_t t = 0; t < m_.s_.num_tensors; ++t) {
      first[t] = kEnd;
      last[t] = -1;
    }
    for (size_t j = 0; j < m_.s_.num_inputs; ++j) {
      int t = m_.s_.inputs[j];
      used[t] = true;
      first[t] = -1;
    }
    for (size_t k = 0; k < m_.s_.num_steps; ++k) {
      const detail::Step& s = m_.steps_[k];
      int16_t ins[3] = {s.a, s.b, s.c};
      for (int16_t t : ins)
        if (t >= 0 && !m_.tensors_[t].is_constant()) {
          used[t] = true;
          if (int(k) > last[t]) last[t] = int(k);
        }
      used[s.out] = true;
      if (int(k) < first[s.out]) first[s.out] = int(k);
      if (int(k) > last[s.out]) last[s.out] = int(k);
    }
    for (size_t j = 0; j < m_.s_.num_outputs; ++j) last[m_.s_.outputs[j]] = kEnd;
    int16_t order[kMaxTensors];
    size_t count = 0;
    uint64_t no_reuse = 0;
    for (size_t t = 0; t < m_.s_.num_tensors; ++t) {
      m_.tensors_[t].arena_offset = -1;
      if (used[t] && !m_.tensors_[t].is_constant()) {
        order[count++] = int16_t(t);
        no_reuse += align_up(m_.tensors_[t].bytes);
      }
    }
    for (size_t i = 1; i < count; ++i)  // insertion sort: size descending, then index
      for (size_t j = i; j > 0 && m_.tensors_[order[j]].bytes > m_.tensors_[order[j - 1]].bytes; --j) {
        int16_t tmp = order[j];
        order[j] = order[j - 1];
        order[j - 1] = tmp;
      }
    uint64_t total = 0;
    for (size_t i = 0; i < count; ++i) {
      int t = order[i];
      uint32_t size = align_up(m_.tensors_[t].bytes);
      uint64_t best = 0;
      for (bool moved = true; moved;) {  // bump past every conflicting placed tensor until none overlaps
        moved = false;
        for (size_t j = 0; j < i; ++j) {
          int u = order[j];
          bool live_together = first[t] <= last[u] && first[u] <= last[t];
          uint64_t uo = uint64_t(m_.tensors_[u].arena_offset), ue = uo + align_up(m_.tensors_[u].bytes);
          if (live_together && best < ue && uo < best + size) {
            best = ue;
            moved = true;
          }
        }
      }
      if (best + size > kMaxArenaBytes)
        return r_.fail(Status::kTooLarge).s("activations need more than ").u(kMaxArenaBytes).s(" bytes of arena"), false;
      m_.tensors_[t].arena_offset = int32_t(best);
      if (best + size > total) total = best + size;
    }
    m_.s_.activation_bytes = uint32_t(total);
    m_.s_.activation_bytes_no_reuse = uint32_t(no_reuse);
    for (size_t k = 0; k < m_.s_.num_steps; ++k) {
      detail::Step& s = m_.steps_[k];
      if (s.kind == detail::StepKind::kLutI8 || s.kind == detail::StepKind::kBinaryI8) {
        s.persistent = uint32_t(total);
        total += s.kind == detail::StepKind::kLutI8 ? 256 : align_up(sizeof(kernels::BinaryInt8Params));
        continue;
      }
      if (s.kind != detail::StepKind::kFcI8) continue;
      s.persistent = uint32_t(total);
      total += align_up(uint64_t(8) * (s.per_channel ? uint32_t(s.out_dim) : 1u));
      if (total > kMaxArenaBytes)
        return r_.fail(Status::kTooLarge).s("arena would exceed ").u(kMaxArenaBytes).s(" bytes"), false;
    }
    m_.s_.arena_bytes = uint32_t(total);
    return true;
  }

  ModelBase& m_;
  fb::Reader r_;
  fb::Vec opcodes_, buffers_;
  int16_t producer_[kMaxTensors];
};

Status ModelBase::open(const void* data, size_t size, Error* error) {
  Error local;
  Error* e = error ? error : &local;
  *e = Error{};
  s_ = detail::ModelState{};
  s_.base = static_cast<const uint8_t*>(data);
  s_.size = size;
  s_.tensors = tensors_;
  s_.ops = ops_;
  s_.steps = steps_;
  if (!tensors_) {
    Msg(e, Status::kBadArgument).s("model object has no tables (a prepared model cannot be reopened)");
    return e->status;
  }
  if (!data) {
    Msg(e, Status::kBadArgument).s("no model data (null pointer)");
    return e->status;
  }
  if (size > 0x7fffffffu) {
    Msg(e, Status::kTooLarge).s("file is ").u(size).s(" bytes, above 2 GiB");
    return e->status;
  }
  if (reinterpret_cast<uintptr_t>(data) % 4 != 0) {
    Msg(e, Status::kBadArgument).s("model data must be at least 4-byte aligned in memory");
    return e->status;
  }
  Loader loader(*this, s_.base, uint32_t(size), e);
  if (!loader.run()) {
    s_.num_tensors = s_.num_ops = s_.num_steps = 0;
    s_.num_metadata = 0;
    if (e->status == Status::kOk) Msg(e, Status::kMalformed).s("invalid model");
    return e->status;
  }
  s_.ok = true;
  *e = Error{};
  return Status::kOk;
}

}  // namespace nnfc::nn
