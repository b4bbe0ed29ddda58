// TFLite enumerations the engine understands, with TFLite's own numeric values.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::nn {

inline constexpr size_t kMaxRank = 6;

// TFLite TensorType codes (only the ones a supported op can use are accepted by Model::open).
enum class TensorType : uint8_t {
  kFloat32 = 0,
  kInt32 = 2,
  kUint8 = 3,
  kInt64 = 4,
  kInt16 = 7,
  kInt8 = 9,
};
const char* tensor_type_name(TensorType t);       // "float32", "int8", ...
const char* tensor_type_name_code(int32_t code);  // any TFLite code, "unknown" if not a known one
size_t tensor_type_size(TensorType t);

// TFLite BuiltinOperator codes of the supported ops.
enum class BuiltinOp : int32_t {
  kAdd = 0,
  kDequantize = 6,
  kFullyConnected = 9,
  kLogistic = 14,
  kMul = 18,
  kRelu = 19,
  kRelu6 = 21,
  kReshape = 22,
  kTanh = 28,
  kSub = 41,
  kQuantize = 114,
};
const char* builtin_op_name(int32_t code);  // any TFLite builtin code: "FULLY_CONNECTED", "CONV_2D", ...

// TFLite ActivationFunctionType (fused activations).
enum class Activation : uint8_t {
  kNone = 0,
  kRelu = 1,
  kReluN1To1 = 2,
  kRelu6 = 3,
  kTanh = 4,
  kSignBit = 5,
};
const char* activation_name(Activation a);

}  // namespace nnfc::nn
