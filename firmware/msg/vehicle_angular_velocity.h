// Estimated body rates (the control loops' gyro), published at the gyro rate: 650 Hz as on the paper's
// Pixracer Pro. The neural module runs on each publish of this topic.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_angular_velocity_s {
  // Older than this (us), a consumer treats the angular velocity as missing: the commander's checks and the
  // neural module's inputs use this one limit (PX4's later checks, CONVENTIONS.md).
  static constexpr uint64_t kStaleAfterUs = 10000;
  uint64_t timestamp;
  uint64_t timestamp_sample;
  float xyz[3];             // rad/s, body FRD
  float xyz_derivative[3];  // rad/s^2, body FRD (filtered)
};
NNFC_MSG_FORMAT(vehicle_angular_velocity_s, "vehicle_angular_velocity",
                NNFC_MSG_FIELD(vehicle_angular_velocity_s, timestamp),
                NNFC_MSG_FIELD(vehicle_angular_velocity_s, timestamp_sample),
                NNFC_MSG_FIELD(vehicle_angular_velocity_s, xyz),
                NNFC_MSG_FIELD(vehicle_angular_velocity_s, xyz_derivative))
}  // namespace nnfc::msg
