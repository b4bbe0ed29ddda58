// Estimated attitude: unit quaternion (w, x, y, z), Hamilton, rotating body FRD into world NED.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_attitude_s {
  // Older than this (us), a consumer treats the attitude as missing: the commander's checks and the
  // neural module's inputs use this one limit (PX4's later checks, CONVENTIONS.md).
  static constexpr uint64_t kStaleAfterUs = 50000;
  uint64_t timestamp;
  uint64_t timestamp_sample;
  float q[4];
};
NNFC_MSG_FORMAT(vehicle_attitude_s, "vehicle_attitude", NNFC_MSG_FIELD(vehicle_attitude_s, timestamp),
                NNFC_MSG_FIELD(vehicle_attitude_s, timestamp_sample), NNFC_MSG_FIELD(vehicle_attitude_s, q))
}  // namespace nnfc::msg
