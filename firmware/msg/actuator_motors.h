// Motor commands, normalized [0, 1] per motor in the robot's motor order (PX4 quad-X: 1 front-right,
// 2 rear-left, 3 front-left, 4 rear-right). NaN = motor off (disarmed), as PX4.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct actuator_motors_s {
  static constexpr int kMaxMotors = 8;
  uint64_t timestamp;
  uint64_t timestamp_sample;  // of the gyro sample this command was computed from
  float control[kMaxMotors];
  uint16_t reversible_flags;
};
#define NNFC_F(m) NNFC_MSG_FIELD(actuator_motors_s, m)
NNFC_MSG_FORMAT(actuator_motors_s, "actuator_motors", NNFC_F(timestamp), NNFC_F(timestamp_sample), NNFC_F(control),
                NNFC_F(reversible_flags))
#undef NNFC_F
}  // namespace nnfc::msg
