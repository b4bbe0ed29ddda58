// Raw rate gyro sample, body FRD (from the board's IMU driver, or the simulator's gyro model in SITL).
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct sensor_gyro_s {
  uint64_t timestamp;         // us, when published
  uint64_t timestamp_sample;  // us, when sampled
  float x, y, z;              // rad/s, body FRD
};
NNFC_MSG_FORMAT(sensor_gyro_s, "sensor_gyro", NNFC_MSG_FIELD(sensor_gyro_s, timestamp),
                NNFC_MSG_FIELD(sensor_gyro_s, timestamp_sample), NNFC_MSG_FIELD(sensor_gyro_s, x),
                NNFC_MSG_FIELD(sensor_gyro_s, y), NNFC_MSG_FIELD(sensor_gyro_s, z))
}  // namespace nnfc::msg
