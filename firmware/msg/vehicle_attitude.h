// Estimated attitude: unit quaternion (w, x, y, z), Hamilton, rotating body FRD into world NED.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_attitude_s {
  uint64_t timestamp;
  uint64_t timestamp_sample;
  float q[4];
};
NNFC_MSG_FORMAT(vehicle_attitude_s, "vehicle_attitude", NNFC_MSG_FIELD(vehicle_attitude_s, timestamp),
                NNFC_MSG_FIELD(vehicle_attitude_s, timestamp_sample), NNFC_MSG_FIELD(vehicle_attitude_s, q))
}  // namespace nnfc::msg
