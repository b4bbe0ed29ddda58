// Everything a user of the engine needs: open a model, bind an arena, invoke.
//   nnfc::nn::Model model; nnfc::nn::Error err;
//   if (model.open(policy_tflite, policy_tflite_len, &err) != nnfc::nn::Status::kOk) { /* err.message */ }
//   alignas(16) static uint8_t arena[2048];   // >= model.arena_bytes()
//   nnfc::nn::Interpreter interp; interp.init(model, arena, sizeof arena, &err);
//   float* in = interp.input_f32(0);  ... interp.invoke(); const float* out = interp.output_f32(0);
#pragma once
#include "nn/interpreter.h"
#include "nn/kernels.h"
#include "nn/model.h"
#include "nn/status.h"
#include "nn/types.h"
