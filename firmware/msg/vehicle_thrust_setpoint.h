// Collective thrust demand, normalized, body FRD (z negative = up), input to control allocation.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_thrust_setpoint_s {
  uint64_t timestamp;
  uint64_t timestamp_sample;
  float xyz[3];
};
#define NNFC_F(m) NNFC_MSG_FIELD(vehicle_thrust_setpoint_s, m)
NNFC_MSG_FORMAT(vehicle_thrust_setpoint_s, "vehicle_thrust_setpoint", NNFC_F(timestamp), NNFC_F(timestamp_sample),
                NNFC_F(xyz))
#undef NNFC_F
}  // namespace nnfc::msg
