// ModelBase::open's first stage: the FlatBuffer verified as it is read (every offset, vtable, vector and
// string in bounds, nn/flatbuffer.h) into the tensor and operator tables, and the graph's order checked.
// ModelBase::metadata reads the verified file again.
#include <math.h>
#include <string.h>

#include "nn/flatbuffer.h"
#include "nn/model_open.h"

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
constexpr int kQuantMin = 0, kQuantMax = 1, kQuantScale = 2, kQuantZeroPoint = 3, kQuantDetailsType = 4, kQuantDim = 6;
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
    {BuiltinOp::kAdd, 5, kOptAdd},
    {BuiltinOp::kDequantize, 6, 0},
    {BuiltinOp::kFullyConnected, 13, kOptFullyConnected},
    {BuiltinOp::kLogistic, 3, 0},
    {BuiltinOp::kMul, 7, kOptMul},
    {BuiltinOp::kRelu, 3, 0},
    {BuiltinOp::kRelu6, 3, 0},
    {BuiltinOp::kReshape, 2, kOptReshape},
    {BuiltinOp::kTanh, 3, 0},
    {BuiltinOp::kSub, 5, kOptSub},
    {BuiltinOp::kQuantize, 3, 0},
};

const OpSpec* find_spec(int32_t code) {
  for (const auto& s : kOpSpecs)
    if (int32_t(s.op) == code) return &s;
  return nullptr;
}

constexpr uint32_t kMaxElements = 1u << 26;

bool is_known_type(int8_t t) { return t == 0 || t == 2 || t == 9; }

class ModelReader {
 public:
  ModelReader(detail::OpenModel& m, Error* e) : m_(m), r_(m.s.base, uint32_t(m.s.size), e), e_(e) {}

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
    if (root >= n)
      return r_.fail(Status::kTruncated).s("root table offset ").u(root).s(" past end of file (").u(n).s(" bytes)"),
             false;
    if (!r_.table_at(root, &model, "Model")) return false;
    if (!r_.scalar<uint32_t>(model, f::kModelVersion, 0, &m_.s.version, "Model")) return false;
    if (m_.s.version != 3)
      return r_.fail(Status::kUnsupportedVersion).s("schema version ").u(m_.s.version).s(", expected 3"), false;
    if (!r_.str(model, f::kModelDescription, &m_.s.description, "Model.description")) return false;
    if (!r_.vec(model, f::kModelOpcodes, 4, &opcodes_, "Model.operator_codes")) return false;
    if (!r_.vec(model, f::kModelBuffers, 4, &buffers_, "Model.buffers")) return false;
    fb::Vec v;
    if (!r_.vec(model, f::kModelMetadataBuffer, 4, &v, "Model.metadata_buffer")) return false;
    if (!r_.vec(model, f::kModelSignatureDefs, 4, &v, "Model.signature_defs")) return false;
    m_.s.buffers_vec = buffers_.data;
    m_.s.num_buffers = buffers_.len;
    if (!check_buffers() || !check_opcodes() || !read_metadata(model)) return false;

    fb::Vec subgraphs;
    if (!r_.vec(model, f::kModelSubgraphs, 4, &subgraphs, "Model.subgraphs")) return false;
    if (subgraphs.len != 1)
      return r_.fail(Status::kUnsupportedVersion).s("model has ").u(subgraphs.len).s(" subgraphs, exactly 1 supported"),
             false;
    fb::Table sg;
    if (!r_.elem_table(subgraphs, 0, &sg, "SubGraph")) return false;
    const char* sg_name;
    if (!r_.str(sg, f::kSubgraphName, &sg_name, "SubGraph.name")) return false;
    return read_tensors(sg) && read_io(sg) && read_operators(sg) && check_order();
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
        return r_.fail(Status::kBadBuffer)
                   .s("buffer ")
                   .u(i)
                   .s(": offset ")
                   .u(off)
                   .s(" + size ")
                   .u(sz)
                   .s(" past end of file"),
               false;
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
        return r_.fail(Status::kBadBuffer)
                   .s("metadata ")
                   .name(name)
                   .s(": buffer ")
                   .u(buf)
                   .s(" out of range (")
                   .u(buffers_.len)
                   .s(" buffers)"),
               false;
    }
    m_.s.metadata_vec = md.data;
    m_.s.num_metadata = md.len;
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
        !r_.scalar<uint64_t>(b, f::kBufferOffset, 0, &off, "Buffer") ||
        !r_.scalar<uint64_t>(b, f::kBufferSize, 0, &sz, "Buffer"))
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
    if (tv.len > m_.max_tensors)
      return r_.fail(Status::kTooLarge)
                 .s("model has ")
                 .u(tv.len)
                 .s(" tensors, this model object's capacity is ")
                 .u(m_.max_tensors),
             false;
    m_.s.num_tensors = uint16_t(tv.len);
    for (uint32_t i = 0; i < tv.len; ++i) {
      TensorInfo& t = m_.tensors[i];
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
      if (shape.len > kMaxRank)
        return tfail(Status::kTooLarge, i, t).s("rank ").u(shape.len).s(" above ").u(kMaxRank), false;
      t.rank = uint8_t(shape.len);
      uint64_t ne = 1;
      t.dims = shape.len ? reinterpret_cast<const int32_t*>(r_.bytes() + shape.data) : nullptr;
      for (uint32_t d = 0; d < shape.len; ++d) {
        int32_t dim = r_.i32_at(shape, d);
        if (dim <= 0)
          return tfail(Status::kBadTensor, i, t).s("dimension ").u(d).s(" is ").i(dim).s(" (must be >= 1)"), false;
        ne *= uint64_t(dim);
        if (ne > kMaxElements)
          return tfail(Status::kTooLarge, i, t).s("more than ").u(kMaxElements).s(" elements"), false;
      }
      t.num_elements = uint32_t(ne);
      t.bytes = uint32_t(ne * tensor_type_size(t.type));
      if (buf >= buffers_.len)
        return tfail(Status::kBadBuffer, i, t).s("buffer ").u(buf).s(" out of range (").u(buffers_.len).s(" buffers)"),
               false;
      uint32_t size = 0;
      if (!buffer_data(buf, &t.data, &size)) return false;
      if (t.data) {
        if (size != t.bytes)
          return tfail(Status::kBadBuffer, i, t)
                     .s("buffer ")
                     .u(buf)
                     .s(" has ")
                     .u(size)
                     .s(" bytes, shape and type need ")
                     .u(t.bytes),
                 false;
        size_t align = tensor_type_size(t.type);
        if (reinterpret_cast<uintptr_t>(t.data) % align != 0)
          return tfail(Status::kMalformed, i, t)
                     .s("data misaligned in memory (load the model at a 16-byte aligned address)"),
                 false;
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
      if (!(s > 0.0f) || !isfinite(s))
        return tfail(Status::kBadTensor, i, t).s("quantization scale ").u(k).s(" not a positive finite number"), false;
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
    if (!r_.vec(sg, f::kSubgraphInputs, 4, &in, "SubGraph.inputs") ||
        !r_.vec(sg, f::kSubgraphOutputs, 4, &out, "SubGraph.outputs"))
      return false;
    if (in.len < 1 || in.len > kMaxIo || out.len < 1 || out.len > kMaxIo)
      return r_.fail(Status::kBadGraph)
                 .s("graph has ")
                 .u(in.len)
                 .s(" inputs and ")
                 .u(out.len)
                 .s(" outputs (1 to ")
                 .u(kMaxIo)
                 .s(" each supported)"),
             false;
    for (int pass = 0; pass < 2; ++pass) {
      const fb::Vec& v = pass ? out : in;
      int16_t* dst = pass ? m_.s.outputs : m_.s.inputs;
      for (uint32_t k = 0; k < v.len; ++k) {
        int32_t t = r_.i32_at(v, k);
        if (t < 0 || uint32_t(t) >= m_.s.num_tensors)
          return r_.fail(Status::kBadGraph)
                     .s(pass ? "graph output " : "graph input ")
                     .u(k)
                     .s(" is tensor ")
                     .i(t)
                     .s(", out of range (")
                     .u(m_.s.num_tensors)
                     .s(" tensors)"),
                 false;
        if (m_.tensors[t].is_constant())
          return r_.fail(Status::kBadGraph)
                     .s(pass ? "graph output " : "graph input ")
                     .u(k)
                     .s(" is constant tensor ")
                     .i(t),
                 false;
        if (pass == 0)
          for (uint32_t j = 0; j < k; ++j)
            if (dst[j] == t)
              return r_.fail(Status::kBadGraph).s("tensor ").i(t).s(" listed twice as graph input"), false;
        dst[k] = int16_t(t);
      }
    }
    m_.s.num_inputs = uint8_t(in.len);
    m_.s.num_outputs = uint8_t(out.len);
    return true;
  }

  Msg ofail(Status s, uint32_t k) { return detail::op_error(e_, s, k, m_.ops[k].op); }

  bool read_operators(const fb::Table& sg) {
    fb::Vec ov;
    if (!r_.vec(sg, f::kSubgraphOperators, 4, &ov, "SubGraph.operators")) return false;
    if (ov.len > m_.max_ops)
      return r_.fail(Status::kTooLarge)
                 .s("model has ")
                 .u(ov.len)
                 .s(" operators, this model object's capacity is ")
                 .u(m_.max_ops),
             false;
    if (ov.len == 0) return r_.fail(Status::kBadGraph).s("model has no operators"), false;
    for (uint32_t k = 0; k < ov.len; ++k) {
      OperatorInfo& op = m_.ops[k];
      op = OperatorInfo{};
      fb::Table ot;
      uint32_t idx = 0;
      uint8_t opt_type = 0;
      fb::Vec ins, outs, v;
      if (!r_.elem_table(ov, k, &ot, "Operator") || !r_.scalar<uint32_t>(ot, f::kOpOpcodeIndex, 0, &idx, "Operator") ||
          !r_.vec(ot, f::kOpInputs, 4, &ins, "Operator.inputs") ||
          !r_.vec(ot, f::kOpOutputs, 4, &outs, "Operator.outputs") ||
          !r_.scalar<uint8_t>(ot, f::kOpOptionsType, 0, &opt_type, "Operator") ||
          !r_.vec(ot, f::kOpCustomOptions, 1, &v, "Operator.custom_options") ||
          !r_.vec(ot, f::kOpMutatingInputs, 1, &v, "Operator.mutating_variable_inputs") ||
          !r_.vec(ot, f::kOpIntermediates, 4, &v, "Operator.intermediates"))
        return false;
      if (idx >= opcodes_.len)
        return r_.fail(Status::kBadGraph)
                   .s("operator ")
                   .u(k)
                   .s(": opcode_index ")
                   .u(idx)
                   .s(" out of range (")
                   .u(opcodes_.len)
                   .s(" operator codes)"),
               false;
      int32_t code, version;
      const char* custom;
      if (!opcode(idx, &code, &version, &custom)) return false;
      if (code == kCustomOp)
        return r_.fail(Status::kUnsupportedOp).s("operator ").u(k).s(": custom op ").name(custom).s(" not supported"),
               false;
      const OpSpec* spec = find_spec(code);
      if (!spec)
        return r_.fail(Status::kUnsupportedOp).s("operator ").u(k).s(": unsupported op ").s(builtin_op_name(code)),
               false;
      op.op = spec->op;
      m_.s.num_ops = uint16_t(k + 1);
      if (version < 1 || version > spec->max_version)
        return ofail(Status::kUnsupportedOp, k)
                   .s("version ")
                   .i(version)
                   .s(" not supported (1 to ")
                   .i(spec->max_version)
                   .s(")"),
               false;
      op.version = uint8_t(version);
      if (ins.len > kMaxOpInputs || outs.len != 1)
        return ofail(Status::kBadGraph, k).u(ins.len).s(" inputs and ").u(outs.len).s(" outputs"), false;
      op.num_inputs = uint8_t(ins.len);
      op.num_outputs = 1;
      for (uint32_t j = 0; j <= ins.len; ++j) {
        bool is_out = j == ins.len;
        int32_t t = is_out ? r_.i32_at(outs, 0) : r_.i32_at(ins, j);
        if (t < -1 || t >= int32_t(m_.s.num_tensors) || (is_out && t < 0))
          return ofail(Status::kBadGraph, k)
                     .s(is_out ? "output " : "input ")
                     .u(is_out ? 0 : j)
                     .s(" is tensor ")
                     .i(t)
                     .s(", out of range (")
                     .u(m_.s.num_tensors)
                     .s(" tensors)"),
                 false;
        if (is_out)
          op.output = int16_t(t);
        else
          op.inputs[j] = int16_t(t);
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
      return ofail(Status::kMalformed, k).s("builtin_options type ").u(opt_type).s(", expected ").u(spec->options),
             false;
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
    for (uint32_t k = 0; k < m_.s.num_ops; ++k) {
      int t = m_.ops[k].output;
      const TensorInfo& ti = m_.tensors[t];
      if (ti.is_constant()) return ofail(Status::kBadGraph, k).s("writes constant tensor ").i(t), false;
      for (size_t j = 0; j < m_.s.num_inputs; ++j)
        if (m_.s.inputs[j] == t) return ofail(Status::kBadGraph, k).s("writes graph input tensor ").i(t), false;
      if (producer_[t] >= 0)
        return ofail(Status::kBadGraph, k).s("tensor ").i(t).s(" already written by operator ").i(producer_[t]), false;
      producer_[t] = int16_t(k);
    }
    for (uint32_t k = 0; k < m_.s.num_ops; ++k) {
      const OperatorInfo& op = m_.ops[k];
      for (int j = 0; j < op.num_inputs; ++j) {
        int t = op.inputs[j];
        if (t < 0 || m_.tensors[t].is_constant() || is_graph_input(t)) continue;
        if (producer_[t] < 0)
          return ofail(Status::kBadGraph, k)
                     .s("reads tensor ")
                     .i(t)
                     .s(" that is neither constant, a graph input, nor written by an operator"),
                 false;
        if (producer_[t] == int16_t(k))
          return ofail(Status::kBadGraph, k).s("cycle: reads its own output tensor ").i(t), false;
        if (producer_[t] > int16_t(k))
          return ofail(Status::kBadGraph, k)
                     .s("reads tensor ")
                     .i(t)
                     .s(" before operator ")
                     .i(producer_[t])
                     .s(" writes it (cycle or invalid order)"),
                 false;
      }
    }
    for (size_t j = 0; j < m_.s.num_outputs; ++j) {
      int t = m_.s.outputs[j];
      if (producer_[t] < 0 && !is_graph_input(t))
        return r_.fail(Status::kBadGraph).s("graph output ").u(j).s(" (tensor ").i(t).s(") is never written"), false;
    }
    return true;
  }

  bool is_graph_input(int t) const {
    for (size_t j = 0; j < m_.s.num_inputs; ++j)
      if (m_.s.inputs[j] == t) return true;
    return false;
  }

  detail::OpenModel& m_;
  fb::Reader r_;
  Error* e_;
  fb::Vec opcodes_, buffers_;
  int16_t producer_[kMaxTensors];
};

}  // namespace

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

namespace detail {
bool read_model(OpenModel& m, Error* e) { return ModelReader(m, e).run(); }
}  // namespace detail

}  // namespace nnfc::nn
