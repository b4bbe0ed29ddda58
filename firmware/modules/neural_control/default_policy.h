// The policy compiled into the firmware (a C array generated at build time from a .tflite, see
// CMakeLists.txt): nnfc's shipped policy from models/ once there is one, else PX4's X500 policy.
#pragma once
#include <stddef.h>

namespace nnfc::neural_control {

struct PolicyBlob {
  const unsigned char* data;  // 16-byte aligned
  size_t size;                // 0 when the build had no policy file
  const char* source;         // file it was generated from
};
PolicyBlob default_policy();

}  // namespace nnfc::neural_control
