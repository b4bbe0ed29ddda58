// Checks that a .tflite model can be a position-tracking policy (one float32 input of 15 elements, one
// float32 output of 4, batch 1) and reads its action spec from the "nnfc_policy" JSON metadata that
// export/ writes ({"thrust": {"t_min_n": .., "t_max_n": ..}}). Models without it (PX4's X500 policy)
// get the Aerial Gym X500 spec, 0..8 N.
#pragma once
#include <stddef.h>

#include "modules/neural_control/action_mapping.h"
#include "nn/nn.h"

namespace nnfc::neural_control {

inline constexpr const char* kPolicyMetadataName = "nnfc_policy";

struct PolicyInfo {
  ThrustSpec thrust;
  bool spec_from_metadata = false;
  float rate_hz = 0.f;    // from the metadata; 0 if not given
  float extf_k = 0.f;     // the lean into the external force it was trained with (metadata extf_k); 0: none
  float extf_tilt = 0.f;  // the tilt into it it was trained with (metadata extf_tilt); 0: none
};

// nullptr if `model` fits; else why not (static text, e.g. "input 0 has 12 elements, the policy needs 15").
// Fills *info on success. `detail` (optional, >= 64 bytes) receives the message with numbers filled in.
const char* check_policy_model(const nn::ModelBase& model, PolicyInfo* info, char* detail = nullptr,
                               size_t detail_size = 0);

// Number after "key": in a JSON text (first occurrence; key includes no quotes). False if absent or
// not a number. No heap, no locale: for the metadata's few plain numbers.
bool json_number(const char* json, size_t size, const char* key, float* out);

}  // namespace nnfc::neural_control
