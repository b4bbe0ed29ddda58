// A verified, zero-copy view of a .tflite model held in memory (flash on the target).
// Model::open() checks everything once (FlatBuffers structure, supported ops, tensor types and shapes,
// buffers, operator order, arena plan); afterwards nothing in the file is re-checked or copied:
// weights are read in place. Freestanding C++17: no heap, no exceptions; capacities are compile-time.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "nn/status.h"
#include "nn/types.h"

namespace nnfc::nn {

#ifndef NNFC_NN_MAX_TENSORS
#define NNFC_NN_MAX_TENSORS 64
#endif
#ifndef NNFC_NN_MAX_OPERATORS
#define NNFC_NN_MAX_OPERATORS 32
#endif
#ifndef NNFC_NN_MAX_ARENA_BYTES
#define NNFC_NN_MAX_ARENA_BYTES (16u << 20)
#endif
inline constexpr size_t kMaxTensors = NNFC_NN_MAX_TENSORS;
inline constexpr size_t kMaxOperators = NNFC_NN_MAX_OPERATORS;
inline constexpr size_t kMaxIo = 4;          // graph inputs/outputs
inline constexpr size_t kMaxOpInputs = 3;    // FULLY_CONNECTED: input, weights, bias
inline constexpr size_t kArenaAlign = 16;    // arena base and every planned offset
inline constexpr size_t kMaxArenaBytes = NNFC_NN_MAX_ARENA_BYTES;

struct TensorInfo {
  TensorType type = TensorType::kFloat32;
  uint8_t rank = 0;
  int32_t dims[kMaxRank] = {};
  uint32_t num_elements = 0;
  uint32_t bytes = 0;
  // Quantization (num_scales == 0: none). scale/zero_point are the first (or only) channel's;
  // per-channel scales are read in place through scale_at().
  uint32_t num_scales = 0;
  float scale = 0.0f;
  int32_t zero_point = 0;
  int32_t quantized_dimension = 0;
  const char* name = "";              // NUL-terminated, points into the model
  const uint8_t* data = nullptr;      // constant tensor: its bytes in the model; else nullptr
  int32_t arena_offset = -1;          // activation tensor: byte offset in the arena; else -1
  float scale_at(uint32_t channel) const;   // per-channel scale (channel < num_scales)
  int32_t zero_point_at(uint32_t channel) const;
  bool is_constant() const { return data != nullptr; }
  const uint8_t* scales_ = nullptr;   // in-model float vector (verified aligned)
  const uint8_t* zero_points_ = nullptr;  // in-model int64 vector, or nullptr
};

struct OperatorInfo {
  BuiltinOp op = BuiltinOp::kAdd;     // effective op code: max(builtin_code, deprecated_builtin_code)
  int32_t version = 1;
  Activation activation = Activation::kNone;
  bool keep_num_dims = false;         // FULLY_CONNECTED
  uint8_t num_inputs = 0;
  uint8_t num_outputs = 0;
  int16_t inputs[kMaxOpInputs] = {-1, -1, -1};  // tensor indices; -1 = absent optional input
  int16_t output = -1;                // every supported op has exactly one output
};

namespace detail {
// One step of the execution plan built by open(): ops after fusion (FULLY_CONNECTED without bias
// followed by ADD of a constant bias runs as one step), with everything the kernel needs.
enum class StepKind : uint8_t {
  kFcF32, kFcI8, kBinaryF32, kBinaryBroadcastF32, kClampF32, kTanhF32, kLogisticF32, kCopy,
  kQuantize, kDequantize,
  kLutI8,                             // int8 TANH / LOGISTIC: 256-entry table built by Interpreter::init
  kBinaryI8,                          // int8 ADD / SUB / MUL (broadcasting); parameters built by init
};
struct Step {
  StepKind kind = StepKind::kCopy;
  uint8_t binop = 0;                  // kernels::BinaryOp
  bool per_channel = false;           // kFcI8
  int16_t a = -1, b = -1, c = -1;     // tensor indices: input, weights/rhs, bias (-1 = none)
  int16_t out = -1;
  int16_t op = -1;                    // index of the (last) operator it implements
  int32_t batches = 0, in_dim = 0, out_dim = 0;
  uint32_t n = 0;                     // elements (elementwise ops) or bytes (kCopy)
  float lo = 0, hi = 0;               // float activation range
  int32_t qlo = 0, qhi = 0;           // int8 activation range
  int32_t in_offset = 0, out_offset = 0;
  float scale = 0;                    // quantize/dequantize
  int32_t zero_point = 0;
  uint32_t persistent = 0;            // kFcI8: byte offset of multipliers then shifts in the arena;
                                      // kLutI8: of the 256-byte table (indexed by uint8_t(x));
                                      // kBinaryI8: of its kernels::BinaryInt8Params
};
}  // namespace detail

struct MetadataInfo {
  const char* name = "";
  const uint8_t* data = nullptr;      // the metadata buffer's bytes in the model (may be empty)
  uint32_t size = 0;
};

class Model {
 public:
  // Verifies the whole file. `data` must stay valid and unchanged while the Model is used, and be
  // at least 4-byte aligned (16 recommended; TFLite aligns buffers to 16 from the file start).
  // On failure returns the error, writes a message to *error (if given), and the Model is unusable.
  Status open(const void* data, size_t size, Error* error = nullptr);
  bool ok() const { return ok_; }

  size_t arena_bytes() const { return arena_bytes_; }   // activations (with reuse) + persistent data
  size_t activation_bytes() const { return activation_bytes_; }  // the activation part alone
  size_t activation_bytes_without_reuse() const { return activation_bytes_no_reuse_; }

  size_t num_tensors() const { return num_tensors_; }
  const TensorInfo& tensor(size_t i) const { return tensors_[i]; }
  size_t num_operators() const { return num_ops_; }
  const OperatorInfo& op(size_t i) const { return ops_[i]; }
  size_t num_inputs() const { return num_inputs_; }
  size_t num_outputs() const { return num_outputs_; }
  int input_index(size_t i) const { return inputs_[i]; }     // tensor index of graph input i
  int output_index(size_t i) const { return outputs_[i]; }
  const TensorInfo& input(size_t i) const { return tensors_[inputs_[i]]; }
  const TensorInfo& output(size_t i) const { return tensors_[outputs_[i]]; }

  size_t num_metadata() const { return num_metadata_; }
  MetadataInfo metadata(size_t i) const;   // i < num_metadata()
  const char* description() const { return description_; }
  uint32_t schema_version() const { return version_; }

  uint64_t macs() const;             // multiply-accumulates per inference
  uint64_t parameter_count() const;  // elements of all constant tensors

  // The execution plan (after fusion); used by Interpreter, shown by `nnfc inspect`.
  size_t num_steps() const { return num_steps_; }
  const detail::Step& step(size_t i) const { return steps_[i]; }

 private:
  const uint8_t* base_ = nullptr;
  size_t size_ = 0;
  bool ok_ = false;
  uint32_t version_ = 0;
  const char* description_ = "";
  size_t num_tensors_ = 0, num_ops_ = 0, num_inputs_ = 0, num_outputs_ = 0, num_metadata_ = 0;
  size_t arena_bytes_ = 0, activation_bytes_ = 0, activation_bytes_no_reuse_ = 0;
  uint32_t metadata_vec_ = 0;        // file offset of Model.metadata's first element (0 = none)
  uint32_t buffers_vec_ = 0;         // file offset of Model.buffers' first element
  uint32_t num_buffers_ = 0;
  TensorInfo tensors_[kMaxTensors];
  OperatorInfo ops_[kMaxOperators];
  detail::Step steps_[kMaxOperators];
  size_t num_steps_ = 0;
  int16_t inputs_[kMaxIo] = {};
  int16_t outputs_[kMaxIo] = {};
  friend class Loader;
};

}  // namespace nnfc::nn
