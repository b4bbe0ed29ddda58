// What the neural module did in one control step (as PX4's neural_control): its 15 observations, the
// network's 4 outputs, and its timings in microseconds.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct neural_control_s {
  uint64_t timestamp;
  float observation[15];
  float network_output[4];
  int32_t controller_time;  // us, whole control step
  int32_t inference_time;   // us, model invoke only
};
#define NNFC_F(m) NNFC_MSG_FIELD(neural_control_s, m)
NNFC_MSG_FORMAT(neural_control_s, "neural_control", NNFC_F(timestamp), NNFC_F(observation), NNFC_F(network_output),
                NNFC_F(controller_time), NNFC_F(inference_time))
#undef NNFC_F
}  // namespace nnfc::msg
