// `nnfc inspect FILE.tflite`: what the verified model holds: operators, tensors (shape, type,
// quantization), the execution plan, arena size, MACs, parameter count and metadata.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.h"
#include "export/tflite_file.h"
#include "nn/nn.h"
#include "nn/steps.h"

namespace nnfc::cli {
namespace {

std::string shape_str(const nn::TensorInfo& t) {
  std::string s = "[";
  for (int d = 0; d < t.rank; ++d) s += (d ? "," : "") + std::to_string(t.dims[d]);
  return s + "]";
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string quant_str(const nn::TensorInfo& t) {
  if (t.num_scales == 0) return "";
  if (t.num_scales == 1) return " scale " + fmt("%.9g", t.scale) + " zero_point " + std::to_string(t.zero_point);
  return " per-channel (" + std::to_string(t.num_scales) + " scales on dim " + std::to_string(t.quantized_dimension) +
         ", first " + fmt("%.9g", t.scale_at(0)) + ")";
}

// Metadata shown as text when it is printable (JSON included), else as a byte count and a hex preview.
std::string metadata_str(const nn::MetadataInfo& m) {
  size_t n = m.size;
  while (n > 0 && m.data[n - 1] == 0) --n;  // C strings stored with their terminator
  bool text = n > 0;
  for (size_t i = 0; i < n && text; ++i) {
    const unsigned char c = m.data[i];
    text = c >= 32 || c == '\n' || c == '\r' || c == '\t';
  }
  if (text) return std::string(reinterpret_cast<const char*>(m.data), n);
  std::string s = "(binary) ";
  const char* hex = "0123456789abcdef";
  for (size_t i = 0; i < m.size && i < 24; ++i) {
    s += hex[m.data[i] >> 4];
    s += hex[m.data[i] & 15];
    s += ' ';
  }
  if (m.size > 24) s += "...";
  return s;
}

const char* step_name(nn::detail::StepKind k) {
  using K = nn::detail::StepKind;
  switch (k) {
    case K::kFcF32:
      return "fully_connected_f32";
    case K::kFcI8:
      return "fully_connected_i8";
    case K::kBinaryF32:
      return "binary_f32";
    case K::kBinaryBroadcastF32:
      return "binary_broadcast_f32";
    case K::kClampF32:
      return "clamp_f32";
    case K::kTanhF32:
      return "tanh_f32";
    case K::kLogisticF32:
      return "logistic_f32";
    case K::kCopy:
      return "copy";
    case K::kQuantize:
      return "quantize_f32_i8";
    case K::kDequantize:
      return "dequantize_i8_f32";
    case K::kLutI8:
      return "lut_i8";
    case K::kBinaryI8:
      return "binary_broadcast_i8";
  }
  return "?";
}

struct Options {
  std::string file;
};

RegisterCommand reg{
    "inspect", "Show a .tflite model: operators, tensors, quantization, arena, MACs, metadata",
    [](CLI::App& sub) -> RunFn {
      auto o = std::make_shared<Options>();
      sub.add_option("file", o->file, "Model (.tflite)")->required();
      return [o]() {
        const exporter::TfliteModel file = exporter::open_tflite(o->file);
        const nn::Model& m = *file.model;
        std::string s;
        s += o->file + ": TFLite schema " + std::to_string(m.schema_version()) + ", " +
             std::to_string(file.file.size()) + " bytes, verified\n";
        if (*m.description()) s += "description: " + std::string(m.description()) + "\n";
        auto io = [&](const char* what, size_t n, auto get) {
          for (size_t i = 0; i < n; ++i) {
            const int t = get(i);
            const nn::TensorInfo& ti = m.tensor(size_t(t));
            s += std::string(what) + " " + std::to_string(i) + ": tensor " + std::to_string(t) + " '" + ti.name + "' " +
                 nn::tensor_type_name(ti.type) + " " + shape_str(ti) + quant_str(ti) + "\n";
          }
        };
        io("input", m.num_inputs(), [&](size_t i) { return m.input_index(i); });
        io("output", m.num_outputs(), [&](size_t i) { return m.output_index(i); });
        s += "operators (" + std::to_string(m.num_operators()) + "):\n";
        for (size_t k = 0; k < m.num_operators(); ++k) {
          const nn::OperatorInfo& op = m.op(k);
          s += "  " + std::to_string(k) + " " + nn::builtin_op_name(int32_t(op.op)) + " v" +
               std::to_string(op.version) + "  in [";
          for (int j = 0; j < op.num_inputs; ++j) s += (j ? ", " : "") + std::to_string(op.inputs[j]);
          s += "] out " + std::to_string(op.output);
          if (op.activation != nn::Activation::kNone)
            s += "  activation " + std::string(nn::activation_name(op.activation));
          if (op.keep_num_dims) s += "  keep_num_dims";
          s += "\n";
        }
        s += "tensors (" + std::to_string(m.num_tensors()) + "):\n";
        for (size_t t = 0; t < m.num_tensors(); ++t) {
          const nn::TensorInfo& ti = m.tensor(t);
          s += "  " + std::to_string(t) + " '" + ti.name + "' " + nn::tensor_type_name(ti.type) + " " + shape_str(ti) +
               " " + std::to_string(ti.bytes) + " B";
          if (ti.is_constant())
            s += " constant";
          else if (ti.arena_offset >= 0)
            s += " arena@" + std::to_string(ti.arena_offset);
          else
            s += " (unused after fusion)";
          s += quant_str(ti) + "\n";
        }
        s += "execution plan (" + std::to_string(m.num_steps()) + " steps";
        if (m.num_steps() < m.num_operators())
          s += "; " + std::to_string(m.num_operators() - m.num_steps()) + " bias ADD fused into FULLY_CONNECTED";
        s += "):\n";
        for (size_t k = 0; k < m.num_steps(); ++k) {
          const nn::detail::Step& st = m.step(k);
          s += "  " + std::to_string(k) + " " + step_name(st.kind) +
               (st.run == nn::detail::run_fc_f32_reference ? " (portable order: quantized later)" : "") +
               " -> tensor " + std::to_string(st.out);
          if (st.kind == nn::detail::StepKind::kFcF32 || st.kind == nn::detail::StepKind::kFcI8)
            s += " (" + std::to_string(st.batches) + " x " + std::to_string(st.in_dim) + " -> " +
                 std::to_string(st.out_dim) + (st.c >= 0 ? ", bias" : ", no bias") + ")";
          s += "\n";
        }
        s += "arena: " + std::to_string(m.arena_bytes()) + " bytes (activations " +
             std::to_string(m.activation_bytes()) + " with buffer reuse, " +
             std::to_string(m.activation_bytes_without_reuse()) + " without; persistent " +
             std::to_string(m.arena_bytes() - m.activation_bytes()) + ")\n";
        s += "MACs per inference: " + std::to_string(m.macs()) + "\n";
        s += "parameters: " + std::to_string(m.parameter_count()) + "\n";
        s += "metadata (" + std::to_string(m.num_metadata()) + "):\n";
        for (size_t i = 0; i < m.num_metadata(); ++i) {
          const nn::MetadataInfo md = m.metadata(i);
          s += "  " + std::string(md.name) + " (" + std::to_string(md.size) + " bytes): " + metadata_str(md) + "\n";
        }
        std::fputs(s.c_str(), stdout);
        return 0;
      };
    }};

}  // namespace
}  // namespace nnfc::cli
