// Raw accelerometer sample: specific force (acceleration minus gravity), body FRD; about (0, 0, -g) at rest.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct sensor_accel_s {
  uint64_t timestamp;
  uint64_t timestamp_sample;
  float x, y, z;  // m/s^2, body FRD
};
NNFC_MSG_FORMAT(sensor_accel_s, "sensor_accel", NNFC_MSG_FIELD(sensor_accel_s, timestamp),
                NNFC_MSG_FIELD(sensor_accel_s, timestamp_sample), NNFC_MSG_FIELD(sensor_accel_s, x),
                NNFC_MSG_FIELD(sensor_accel_s, y), NNFC_MSG_FIELD(sensor_accel_s, z))
}  // namespace nnfc::msg
