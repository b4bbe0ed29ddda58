// Error codes and messages of the nn engine (no exceptions on the firmware side).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::nn {

enum class Status : uint8_t {
  kOk = 0,
  kTruncated,           // the file ends before a structure it refers to
  kBadIdentifier,       // FlatBuffers file identifier is not "TFL3"
  kMalformed,           // FlatBuffers structure invalid: offsets, vtables, alignment, strings
  kUnsupportedVersion,  // schema version is not 3, or more than one subgraph
  kUnsupportedOp,       // op code (reported by name), op version, or custom op we have no kernel for
  kBadTensor,           // tensor type, shape or quantization inconsistent with its use
  kBadBuffer,           // buffer index out of range or buffer size not matching the tensor
  kBadGraph,            // tensor index out of range, operator order invalid, cycle, bad inputs/outputs
  kTooLarge,            // more tensors/operators/dims than the compile-time capacity
  kArenaTooSmall,       // Interpreter::init given less than Model::arena_bytes()
  kBadArgument,         // null pointer, misaligned arena, model not opened
};

const char* status_name(Status s);  // "truncated", "bad_identifier", ...

// What went wrong, for people: e.g. "tensor 7 (dense/MatMul): buffer 12 out of range (9 buffers)".
struct Error {
  Status status = Status::kOk;
  char message[160] = {};
};

}  // namespace nnfc::nn
