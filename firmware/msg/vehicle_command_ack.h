// The commander's answer to each vehicle_command: accepted, or refused with a reason.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_command_ack_s {
  static constexpr uint8_t kAccepted = 0;  // MAVLink MAV_RESULT values
  static constexpr uint8_t kTemporarilyRejected = 1;
  static constexpr uint8_t kDenied = 2;
  static constexpr uint8_t kUnsupported = 3;
  uint64_t timestamp;
  uint32_t command;
  uint8_t result;
  uint8_t source;   // the command's source
  char reason[64];  // "" when accepted
};
#define NNFC_F(m) NNFC_MSG_FIELD(vehicle_command_ack_s, m)
NNFC_MSG_FORMAT(vehicle_command_ack_s, "vehicle_command_ack", NNFC_F(timestamp), NNFC_F(command), NNFC_F(result),
                NNFC_F(source), NNFC_F(reason))
#undef NNFC_F
}  // namespace nnfc::msg
