// The stages of ModelBase::open, one job a file (internal to nn/): model_read.cpp verifies the FlatBuffer
// and reads the tensor and operator tables and the graph; model_steps.cpp makes each operator a checked
// execution step and fuses FULLY_CONNECTED + bias ADD; model_plan.cpp places the activations in the
// arena. Each returns false with the message in *e.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "nn/model.h"
#include "nn/text.h"

namespace nnfc::nn::detail {

// ModelBase's writable tables and its state (s.base, s.size: the file) while open() fills them.
struct OpenModel {
  ModelState& s;
  TensorInfo* tensors;
  OperatorInfo* ops;
  Step* steps;
  size_t max_tensors, max_ops;
};

bool read_model(OpenModel& m, Error* e);
bool build_steps(OpenModel& m, Error* e);
bool plan_arena(OpenModel& m, Error* e);

// A message about operator k: "operator K (NAME): ".
Msg op_error(Error* e, Status s, uint32_t k, BuiltinOp op);

}  // namespace nnfc::nn::detail
