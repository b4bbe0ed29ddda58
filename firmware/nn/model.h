// A verified, zero-copy view of a .tflite model held in memory (flash on the target).
// open() checks everything once (FlatBuffers structure, supported ops, tensor types and shapes,
// buffers, operator order, arena plan); afterwards nothing in the file is re-checked or copied:
// weights and shapes are read in place. Freestanding C++17: no heap, no exceptions.
//
// Capacities are per object: ModelBase holds the plan and points at tensor/operator tables that the
// derived class provides. Model has the default capacity (NNFC_NN_MAX_TENSORS / _OPERATORS: any model
// the host may load); SizedModel<T, O> is sized for a known policy (a firmware build). A model above
// the capacity is rejected (kTooLarge, the message names the limit). A ModelBase can also be a
// constant built from a plan prepared at build time (nn/prepare/): then its tables are in flash.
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
inline constexpr size_t kMaxIo = 4;        // graph inputs/outputs
inline constexpr size_t kMaxOpInputs = 3;  // FULLY_CONNECTED: input, weights, bias
inline constexpr size_t kArenaAlign = 16;  // arena base and every planned offset
inline constexpr size_t kMaxArenaBytes = NNFC_NN_MAX_ARENA_BYTES;

// 48 bytes on a 32-bit target: shapes, names, constant data and per-channel scales stay in the model.
struct TensorInfo {
  const int32_t* dims = nullptr;          // rank entries, the model's shape vector (verified aligned)
  const char* name = "";                  // NUL-terminated, points into the model
  const uint8_t* data = nullptr;          // constant tensor: its bytes in the model; else nullptr
  const uint8_t* scales_ = nullptr;       // in-model float vector (verified aligned)
  const uint8_t* zero_points_ = nullptr;  // in-model int64 vector, or nullptr
  uint32_t num_elements = 0;
  uint32_t bytes = 0;
  // Quantization (num_scales == 0: none). scale/zero_point are the first (or only) channel's;
  // per-channel scales are read in place through scale_at().
  float scale = 0.0f;
  int32_t zero_point = 0;
  int32_t arena_offset = -1;  // activation tensor: byte offset in the arena; else -1
  uint16_t num_scales = 0;
  TensorType type = TensorType::kFloat32;
  uint8_t rank = 0;
  uint8_t quantized_dimension = 0;
  float scale_at(uint32_t channel) const;  // per-channel scale (channel < num_scales)
  int32_t zero_point_at(uint32_t channel) const;
  bool is_constant() const { return data != nullptr; }
};

struct OperatorInfo {
  BuiltinOp op = BuiltinOp::kAdd;  // effective op code: max(builtin_code, deprecated_builtin_code)
  uint8_t version = 1;             // bounded by the op's maximum (<= 13)
  Activation activation = Activation::kNone;
  bool keep_num_dims = false;  // FULLY_CONNECTED
  uint8_t num_inputs = 0;
  uint8_t num_outputs = 0;
  int16_t inputs[kMaxOpInputs] = {-1, -1, -1};  // tensor indices; -1 = absent optional input
  int16_t output = -1;                          // every supported op has exactly one output
};

class ModelBase;
namespace detail {
struct Step;
// Runs one step (or precomputes its persistent data in the arena). Each plan step points at the
// function of its kind, so an image links only the kernels of the plans it contains.
using StepFn = void (*)(const ModelBase& m, const Step& s, uint8_t* arena);
// One step of the execution plan built by open(): ops after fusion (FULLY_CONNECTED without bias
// followed by ADD of a constant bias runs as one step), with everything the kernel needs.
enum class StepKind : uint8_t {
  kFcF32,
  kFcI8,
  kBinaryF32,
  kBinaryBroadcastF32,
  kClampF32,
  kTanhF32,
  kLogisticF32,
  kCopy,
  kQuantize,
  kDequantize,
  kLutI8,     // int8 TANH / LOGISTIC: 256-entry table built by Interpreter::init
  kBinaryI8,  // int8 ADD / SUB / MUL (broadcasting); parameters built by init
};
struct Step {
  StepFn run = nullptr;   // the kernel of `kind`
  StepFn init = nullptr;  // Interpreter::init's precomputation (int8 steps), or nullptr
  StepKind kind = StepKind::kCopy;
  uint8_t binop = 0;               // kernels::BinaryOp
  bool per_channel = false;        // kFcI8
  int16_t a = -1, b = -1, c = -1;  // tensor indices: input, weights/rhs, bias (-1 = none)
  int16_t out = -1;
  int16_t op = -1;  // index of the (last) operator it implements
  int32_t batches = 0, in_dim = 0, out_dim = 0;
  uint32_t n = 0;            // elements (elementwise ops) or bytes (kCopy)
  float lo = 0, hi = 0;      // float activation range
  int32_t qlo = 0, qhi = 0;  // int8 activation range
  int32_t in_offset = 0, out_offset = 0;
  float scale = 0;  // quantize/dequantize
  int32_t zero_point = 0;
  uint32_t persistent = 0;  // kFcI8: byte offset of multipliers then shifts in the arena;
                            // kLutI8: of the 256-byte table (indexed by uint8_t(x));
                            // kBinaryI8: of its kernels::BinaryInt8Params
};
StepFn step_run_fn(StepKind k);
StepFn step_init_fn(StepKind k);

// Everything open() computes, as plain data; a plan prepared at build time is one of these in flash.
struct ModelState {
  const uint8_t* base = nullptr;
  size_t size = 0;
  bool ok = false;
  uint32_t version = 0;
  const char* description = "";
  const TensorInfo* tensors = nullptr;
  const OperatorInfo* ops = nullptr;
  const Step* steps = nullptr;
  uint16_t num_tensors = 0, num_ops = 0, num_steps = 0;
  uint8_t num_inputs = 0, num_outputs = 0;
  int16_t inputs[kMaxIo] = {};
  int16_t outputs[kMaxIo] = {};
  uint32_t arena_bytes = 0, activation_bytes = 0, activation_bytes_no_reuse = 0;
  uint32_t metadata_vec = 0;  // file offset of Model.metadata's first element (0 = none)
  uint32_t num_metadata = 0;
  uint32_t buffers_vec = 0;  // file offset of Model.buffers' first element
  uint32_t num_buffers = 0;
};
}  // namespace detail

struct MetadataInfo {
  const char* name = "";
  const uint8_t* data = nullptr;  // the metadata buffer's bytes in the model (may be empty)
  uint32_t size = 0;
};

class ModelBase {
 public:
  // A model prepared at build time (nn/prepare/): constant, nothing to verify at run time.
  constexpr explicit ModelBase(const detail::ModelState& prepared) : s_(prepared) {}
  ModelBase(const ModelBase&) = delete;  // the tables may belong to the derived object
  ModelBase& operator=(const ModelBase&) = delete;

  // Verifies the whole file. `data` must stay valid and unchanged while the Model is used, and be
  // at least 4-byte aligned (16 recommended; TFLite aligns buffers to 16 from the file start).
  // On failure returns the error, writes a message to *error (if given), and the Model is unusable.
  Status open(const void* data, size_t size, Error* error = nullptr);
  bool ok() const { return s_.ok; }

  size_t max_tensors() const { return max_tensors_; }  // this object's capacity
  size_t max_operators() const { return max_ops_; }

  size_t arena_bytes() const { return s_.arena_bytes; }            // activations (with reuse) + persistent data
  size_t activation_bytes() const { return s_.activation_bytes; }  // the activation part alone
  size_t activation_bytes_without_reuse() const { return s_.activation_bytes_no_reuse; }

  size_t num_tensors() const { return s_.num_tensors; }
  const TensorInfo& tensor(size_t i) const { return s_.tensors[i]; }
  size_t num_operators() const { return s_.num_ops; }
  const OperatorInfo& op(size_t i) const { return s_.ops[i]; }
  size_t num_inputs() const { return s_.num_inputs; }
  size_t num_outputs() const { return s_.num_outputs; }
  int input_index(size_t i) const { return s_.inputs[i]; }  // tensor index of graph input i
  int output_index(size_t i) const { return s_.outputs[i]; }
  const TensorInfo& input(size_t i) const { return s_.tensors[s_.inputs[i]]; }
  const TensorInfo& output(size_t i) const { return s_.tensors[s_.outputs[i]]; }

  size_t num_metadata() const { return s_.num_metadata; }
  MetadataInfo metadata(size_t i) const;  // i < num_metadata()
  const char* description() const { return s_.description; }
  uint32_t schema_version() const { return s_.version; }

  uint64_t macs() const;             // multiply-accumulates per inference
  uint64_t parameter_count() const;  // elements of all constant tensors

  // The execution plan (after fusion); used by Interpreter, shown by `nnfc inspect`.
  size_t num_steps() const { return s_.num_steps; }
  const detail::Step& step(size_t i) const { return s_.steps[i]; }
  // The whole plan as data (what a build-time generator writes out).
  const detail::ModelState& state() const { return s_; }

 protected:
  ModelBase(TensorInfo* tensors, size_t max_tensors, OperatorInfo* ops, detail::Step* steps, size_t max_ops)
      : tensors_(tensors), ops_(ops), steps_(steps), max_tensors_(max_tensors), max_ops_(max_ops) {}

 private:
  detail::ModelState s_;
  // Writable tables (open()); nullptr in a prepared model.
  TensorInfo* tensors_ = nullptr;
  OperatorInfo* ops_ = nullptr;
  detail::Step* steps_ = nullptr;
  size_t max_tensors_ = 0, max_ops_ = 0;
};

// A model with its own tables for up to T tensors and O operators (T <= kMaxTensors, O <= kMaxOperators:
// open() keeps per-tensor scratch of the global maximum on the stack).
template <size_t T, size_t O>
class SizedModel : public ModelBase {
  static_assert(T >= 1 && T <= kMaxTensors && O >= 1 && O <= kMaxOperators, "capacity out of range");

 public:
  SizedModel() : ModelBase(tensors_, T, ops_, steps_, O) {}

 private:
  TensorInfo tensors_[T];
  OperatorInfo ops_[O];
  detail::Step steps_[O];
};

// The default capacity: any model the host may load.
class Model : public SizedModel<kMaxTensors, kMaxOperators> {};

}  // namespace nnfc::nn
