#include "tflite_policy.h"

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "export/tflite_file.h"
#include "learn/position_task.h"
#include "nn/nn.h"

namespace nnfc::cli {

// The .tflite run by the flight controller's engine, one sample at a time, actions clipped as
// neural_control does.
learn::BatchPolicy tflite_batch_policy(const std::string& path) {
  auto file = std::make_shared<exporter::TfliteModel>(exporter::open_tflite(path));
  const nn::Model* model = file->model.get();
  if (model->input(0).num_elements != learn::kObsSize || model->output(0).num_elements != learn::kActSize)
    throw std::runtime_error(path + ": expected 15 inputs and 4 outputs");
  auto arena = std::make_shared<std::vector<std::uint8_t>>(model->arena_bytes() + 16);
  auto interp = std::make_shared<nn::Interpreter>();
  nn::Error err;
  void* aligned = arena->data() + ((16 - reinterpret_cast<std::uintptr_t>(arena->data()) % 16) % 16);
  if (interp->init(*model, aligned, model->arena_bytes(), &err) != nn::Status::kOk)
    throw std::runtime_error(path + ": " + err.message);
  return [file, arena, interp](const float* obs, int n, float* act) {
    for (int i = 0; i < n; ++i) {
      float* in = interp->input_f32(0);
      for (int k = 0; k < learn::kObsSize; ++k) in[k] = obs[static_cast<std::size_t>(i) * learn::kObsSize + k];
      interp->invoke();
      const float* out = interp->output_f32(0);
      for (int j = 0; j < learn::kActSize; ++j) {
        const float a = out[j];
        act[static_cast<std::size_t>(i) * learn::kActSize + j] = a < -1.f ? -1.f : (a > 1.f ? 1.f : a);
      }
    }
  };
}

}  // namespace nnfc::cli
