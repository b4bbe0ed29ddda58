// `nnfc infer FILE.tflite --input x0,x1,... [--json]`: runs a model once through firmware/nn and prints
// its outputs (comma-separated on one line per output tensor; --json: {"outputs": [[...]]}).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.h"
#include "json_out.h"
#include "export/tflite_file.h"
#include "nn/nn.h"

namespace nnfc::cli {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    size_t comma = s.find(',', start);
    if (comma == std::string::npos) comma = s.size();
    std::string item = s.substr(start, comma - start);
    const size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
    start = comma + 1;
  }
  return out;
}

std::string format_float(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", double(v));
  return buf;
}

struct Options {
  std::string file;
  std::string input;
  bool json = false;
};

RegisterCommand reg{
    "infer", "Run a .tflite model once on given input values and print its outputs", [](CLI::App& sub) -> RunFn {
      auto o = std::make_shared<Options>();
      sub.add_option("file", o->file, "Model (.tflite)")->required();
      sub.add_option("--input", o->input,
                     "Input tensor values, comma-separated, in the tensor's type "
                     "(decimals for float32, integers for int8)")
          ->required();
      sub.add_flag("--json", o->json, "Print {\"outputs\": [[...]]}");
      return [o]() {
        const exporter::TfliteModel file = exporter::open_tflite(o->file);
        const nn::Model& model = *file.model;
        if (model.num_inputs() != 1)
          throw std::runtime_error(o->file + ": model has " + std::to_string(model.num_inputs()) +
                                   " inputs; infer takes one");
        const nn::TensorInfo& in = model.input(0);
        const std::vector<std::string> items = split(o->input);
        if (items.size() != in.num_elements)
          throw std::runtime_error(o->file + ": input tensor '" + in.name + "' has " + std::to_string(in.num_elements) +
                                   " elements, --input gave " + std::to_string(items.size()) + " values");
        std::vector<uint8_t> arena_storage(model.arena_bytes() + nn::kArenaAlign);
        uint8_t* arena = arena_storage.data();
        arena += (nn::kArenaAlign - reinterpret_cast<uintptr_t>(arena) % nn::kArenaAlign) % nn::kArenaAlign;
        nn::Interpreter interp;
        nn::Error err;
        if (interp.init(model, arena, model.arena_bytes(), &err) != nn::Status::kOk)
          throw std::runtime_error(o->file + ": " + err.message);
        for (size_t i = 0; i < items.size(); ++i) {
          const std::string& s = items[i];
          char* end = nullptr;
          errno = 0;
          const std::string where = o->file + ": --input value " + std::to_string(i) + " '" + s + "'";
          if (in.type == nn::TensorType::kFloat32) {
            const float v = std::strtof(s.c_str(), &end);
            if (s.empty() || *end != 0 || errno == ERANGE || !std::isfinite(v))
              throw std::runtime_error(where + " is not a finite float32 (input tensor '" + std::string(in.name) +
                                       "')");
            interp.input_f32(0)[i] = v;
          } else if (in.type == nn::TensorType::kInt8) {
            const long v = std::strtol(s.c_str(), &end, 10);
            if (s.empty() || *end != 0 || v < -128 || v > 127)
              throw std::runtime_error(where + " is not an int8 integer in [-128, 127] (input tensor '" +
                                       std::string(in.name) + "')");
            interp.input_i8(0)[i] = int8_t(v);
          } else {
            throw std::runtime_error(o->file + ": input type " + nn::tensor_type_name(in.type) +
                                     " not supported by infer");
          }
        }
        interp.invoke();
        std::string text;
        Json outputs = Json::array();
        for (size_t k = 0; k < model.num_outputs(); ++k) {
          const nn::TensorInfo& out = model.output(k);
          std::string line;
          Json values = Json::array();
          for (uint32_t i = 0; i < out.num_elements; ++i) {
            if (i) line += ",";
            if (out.type == nn::TensorType::kFloat32) {
              const float v = interp.output_f32(k)[i];
              line += format_float(v);
              // The text's shortest float32 form, read back as a number (null when not finite).
              values.push_back(std::isfinite(v) ? Json(std::strtod(format_float(v).c_str(), nullptr)) : Json());
            } else if (out.type == nn::TensorType::kInt8) {
              line += std::to_string(int(interp.output_i8(k)[i]));
              values.push_back(int(interp.output_i8(k)[i]));
            } else {
              const int32_t* p = static_cast<const int32_t*>(interp.output(k));
              line += std::to_string(p[i]);
              values.push_back(p[i]);
            }
          }
          outputs.push_back(std::move(values));
          text += line + "\n";
        }
        if (o->json) text = Json{{"outputs", outputs}}.dump() + "\n";
        std::fputs(text.c_str(), stdout);
        return 0;
      };
    }};

}  // namespace
}  // namespace nnfc::cli
