// Progress of the mission module (setpoint_square): which segment of the timeline, and done.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct mission_status_s {
  uint64_t timestamp;
  uint64_t start_time;  // us, when the mission started (0 before)
  float elapsed;        // s since start
  uint8_t segment;      // 0 start hold, 1..4 corners, 5 back at start
  bool running;
  bool finished;
};
#define NNFC_F(m) NNFC_MSG_FIELD(mission_status_s, m)
NNFC_MSG_FORMAT(mission_status_s, "mission_status", NNFC_F(timestamp), NNFC_F(start_time), NNFC_F(elapsed),
                NNFC_F(segment), NNFC_F(running), NNFC_F(finished))
#undef NNFC_F
}  // namespace nnfc::msg
