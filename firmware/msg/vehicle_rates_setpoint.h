// Output of the attitude loop: body rates (rad/s, FRD) and the collective thrust passed through.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_rates_setpoint_s {
  uint64_t timestamp;
  float roll, pitch, yaw;  // rad/s
  float thrust_body[3];    // normalized
};
#define NNFC_F(m) NNFC_MSG_FIELD(vehicle_rates_setpoint_s, m)
NNFC_MSG_FORMAT(vehicle_rates_setpoint_s, "vehicle_rates_setpoint", NNFC_F(timestamp), NNFC_F(roll), NNFC_F(pitch),
                NNFC_F(yaw), NNFC_F(thrust_body))
#undef NNFC_F
}  // namespace nnfc::msg
