// Position-loop setpoint in local NED (as PX4): NaN in a component means "not controlled"; e.g. land
// sets position.z NaN and velocity.z to the descent speed. Yaw in rad from north.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct trajectory_setpoint_s {
  uint64_t timestamp;
  float position[3];      // m
  float velocity[3];      // m/s (feed-forward when position is set)
  float acceleration[3];  // m/s^2 (feed-forward)
  float jerk[3];          // m/s^3 (unused by the cascade; kept for PX4 compatibility)
  float yaw;              // rad
  float yawspeed;         // rad/s
};
#define NNFC_F(m) NNFC_MSG_FIELD(trajectory_setpoint_s, m)
NNFC_MSG_FORMAT(trajectory_setpoint_s, "trajectory_setpoint", NNFC_F(timestamp), NNFC_F(position), NNFC_F(velocity),
                NNFC_F(acceleration), NNFC_F(jerk), NNFC_F(yaw), NNFC_F(yawspeed))
#undef NNFC_F
}  // namespace nnfc::msg
