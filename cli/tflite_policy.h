// A .tflite policy as a batch policy for learn::evaluate_position: run by the flight controller's nn
// engine, one sample at a time, actions clipped to [-1, 1] as neural_control does.
#pragma once
#include <string>

#include "learn/evaluate.h"

namespace nnfc::cli {

// Throws std::runtime_error naming the file if it cannot be opened, verified, or is not 15 -> 4.
learn::BatchPolicy tflite_batch_policy(const std::string& path);

}  // namespace nnfc::cli
