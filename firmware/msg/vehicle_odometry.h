// External state estimate fed to the estimator (motion capture / an EKF; the simulator's estimate model in
// SITL): pose and velocity in local NED, attitude body FRD -> NED. NaN marks a part that is not provided.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_odometry_s {
  uint64_t timestamp;
  uint64_t timestamp_sample;  // us, when the state was true (timestamp - latency)
  float position[3];          // m, NED
  float q[4];                 // w, x, y, z
  float velocity[3];          // m/s, NED
};
NNFC_MSG_FORMAT(vehicle_odometry_s, "vehicle_odometry", NNFC_MSG_FIELD(vehicle_odometry_s, timestamp),
                NNFC_MSG_FIELD(vehicle_odometry_s, timestamp_sample), NNFC_MSG_FIELD(vehicle_odometry_s, position),
                NNFC_MSG_FIELD(vehicle_odometry_s, q), NNFC_MSG_FIELD(vehicle_odometry_s, velocity))
}  // namespace nnfc::msg
