// Runs a model in nnfc's own engine (firmware/nn) on rows of inputs, in the input tensor's own type.
#pragma once
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "nn/nn.h"

namespace nnfc::test {

inline std::vector<std::vector<double>> run_nn(std::span<const uint8_t> model,
                                               const std::vector<std::vector<double>>& inputs) {
  // The engine reads weights in place and wants the file 16-aligned, as it is in flash.
  struct Free {
    void operator()(void* p) const { std::free(p); }
  };
  const size_t padded = (model.size() + 15) / 16 * 16;
  std::unique_ptr<uint8_t, Free> copy(static_cast<uint8_t*>(std::aligned_alloc(16, padded)));
  std::memcpy(copy.get(), model.data(), model.size());
  nn::Model m;
  nn::Error err;
  if (m.open(copy.get(), model.size(), &err) != nn::Status::kOk)
    throw std::runtime_error(std::string("nn::Model::open: ") + err.message);
  const size_t arena_size = (m.arena_bytes() + 15) / 16 * 16 + 16;
  std::unique_ptr<uint8_t, Free> arena(static_cast<uint8_t*>(std::aligned_alloc(16, arena_size)));
  nn::Interpreter interp;
  if (interp.init(m, arena.get(), arena_size, &err) != nn::Status::kOk)
    throw std::runtime_error(std::string("nn::Interpreter::init: ") + err.message);
  const nn::TensorInfo& in = m.input(0);
  const nn::TensorInfo& out = m.output(0);
  std::vector<std::vector<double>> rows;
  for (const auto& x : inputs) {
    if (x.size() != in.num_elements) throw std::runtime_error("run_nn: input size mismatch");
    for (size_t i = 0; i < x.size(); ++i) {
      if (in.type == nn::TensorType::kFloat32)
        interp.input_f32(0)[i] = static_cast<float>(x[i]);
      else
        interp.input_i8(0)[i] = static_cast<int8_t>(x[i]);
    }
    if (interp.invoke() != nn::Status::kOk) throw std::runtime_error("nn::Interpreter::invoke failed");
    std::vector<double> y(out.num_elements);
    for (size_t i = 0; i < y.size(); ++i)
      y[i] = out.type == nn::TensorType::kFloat32 ? double(interp.output_f32(0)[i]) : double(interp.output_i8(0)[i]);
    rows.push_back(std::move(y));
  }
  return rows;
}

}  // namespace nnfc::test
