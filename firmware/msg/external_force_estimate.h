// The force on the vehicle besides gravity and its own thrust (wind, drag, a pull), world NED, newtons:
// mass x the accelerometer's specific force minus the thrust the motors deliver (estimator/
// external_force_estimator.h). Published by the estimator on every accelerometer sample while EXF_TAU > 0.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct external_force_estimate_s {
  uint64_t timestamp;
  uint64_t timestamp_sample;  // of the accelerometer sample
  float force[3];             // N, world NED, low-passed with EXF_TAU
  bool valid;                 // flying for 3 EXF_TAU (zero until then)
  static constexpr uint64_t kStaleAfterUs = 20000;
};
#define NNFC_F(m) NNFC_MSG_FIELD(external_force_estimate_s, m)
NNFC_MSG_FORMAT(external_force_estimate_s, "external_force_estimate", NNFC_F(timestamp), NNFC_F(timestamp_sample),
                NNFC_F(force), NNFC_F(valid))
#undef NNFC_F
}  // namespace nnfc::msg
