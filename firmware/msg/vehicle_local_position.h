// Estimated position, velocity and acceleration in the local NED frame (origin where the estimator started).
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_local_position_s {
  // Older than this (us), a consumer treats the position as missing: the commander's checks and the
  // neural module's inputs use this one limit (PX4's later checks, CONVENTIONS.md).
  static constexpr uint64_t kStaleAfterUs = 100000;
  uint64_t timestamp;
  uint64_t timestamp_sample;
  float x, y, z;     // m, NED
  float vx, vy, vz;  // m/s, NED
  float ax, ay, az;  // m/s^2, NED
  float heading;     // rad, yaw of body x from north
  bool xy_valid, z_valid, v_xy_valid, v_z_valid;
};
#define NNFC_F(m) NNFC_MSG_FIELD(vehicle_local_position_s, m)
NNFC_MSG_FORMAT(vehicle_local_position_s, "vehicle_local_position", NNFC_F(timestamp), NNFC_F(timestamp_sample),
                NNFC_F(x), NNFC_F(y), NNFC_F(z), NNFC_F(vx), NNFC_F(vy), NNFC_F(vz), NNFC_F(ax), NNFC_F(ay), NNFC_F(az),
                NNFC_F(heading), NNFC_F(xy_valid), NNFC_F(z_valid), NNFC_F(v_xy_valid), NNFC_F(v_z_valid))
#undef NNFC_F
}  // namespace nnfc::msg
