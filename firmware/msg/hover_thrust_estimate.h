// How much thrust the motors deliver per newton the airframe's thrust model predicts for the commands sent,
// relative to the airframe's mass (PX4's topic name; its hover_thrust in the same sense): 1 on the vehicle
// the model describes, 1/1.2 with 20% more mass, 0.85 with motors 15% weaker or a sagging battery.
// Published by the estimator while it flies (estimator/hover_thrust_estimator.h).
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct hover_thrust_estimate_s {
  uint64_t timestamp;
  uint64_t timestamp_sample;  // of the last accelerometer sample in the estimate
  float thrust_ratio;         // delivered / modelled thrust-to-weight; 1 until valid
  float hover_thrust;         // normalized collective command that holds the vehicle (PX4's meaning)
  bool valid;                 // enough time in the air since arming (HTE_TAU)
};
#define NNFC_F(m) NNFC_MSG_FIELD(hover_thrust_estimate_s, m)
NNFC_MSG_FORMAT(hover_thrust_estimate_s, "hover_thrust_estimate", NNFC_F(timestamp), NNFC_F(timestamp_sample),
                NNFC_F(thrust_ratio), NNFC_F(hover_thrust), NNFC_F(valid))
#undef NNFC_F
}  // namespace nnfc::msg
