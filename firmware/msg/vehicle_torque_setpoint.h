// Output of the rate loop: normalized body torque demand (FRD), input to control allocation.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_torque_setpoint_s {
  uint64_t timestamp;
  uint64_t timestamp_sample;
  float xyz[3];  // [-1, 1]
};
#define NNFC_F(m) NNFC_MSG_FIELD(vehicle_torque_setpoint_s, m)
NNFC_MSG_FORMAT(vehicle_torque_setpoint_s, "vehicle_torque_setpoint", NNFC_F(timestamp), NNFC_F(timestamp_sample),
                NNFC_F(xyz))
#undef NNFC_F
}  // namespace nnfc::msg
