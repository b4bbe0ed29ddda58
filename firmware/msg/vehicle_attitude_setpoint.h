// Output of the position/velocity loops: desired attitude and collective thrust (normalized, body FRD,
// thrust_body[2] negative = up).
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_attitude_setpoint_s {
  uint64_t timestamp;
  float q_d[4];
  float thrust_body[3];    // [-1, 1]
  float yaw_sp_move_rate;  // rad/s feed-forward
};
#define NNFC_F(m) NNFC_MSG_FIELD(vehicle_attitude_setpoint_s, m)
NNFC_MSG_FORMAT(vehicle_attitude_setpoint_s, "vehicle_attitude_setpoint", NNFC_F(timestamp), NNFC_F(q_d),
                NNFC_F(thrust_body), NNFC_F(yaw_sp_move_rate))
#undef NNFC_F
}  // namespace nnfc::msg
