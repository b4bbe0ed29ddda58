// A command to the commander (MAVLink MAV_CMD numbering where MAVLink has the command).
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_command_s {
  static constexpr uint32_t kNavLand = 21;        // land here
  static constexpr uint32_t kNavTakeoff = 22;     // param7: altitude above the arming point, m (NaN: MIS_TAKEOFF_ALT)
  static constexpr uint32_t kDoSetMode = 176;     // param1: flight mode id (Commander::mode_id("name"))
  static constexpr uint32_t kMissionStart = 300;  // start the mission module (setpoint_square)
  static constexpr uint32_t kComponentArmDisarm = 400;  // param1: 1 arm, 0 disarm; param2 21196: force
  static constexpr float kForceMagic = 21196.f;
  uint64_t timestamp;
  uint32_t command;
  float param1, param2, param3, param4, param5, param6, param7;
  uint8_t source;  // who sent it (free id: 0 operator/SITL script, modules pick their own)
};
#define NNFC_F(m) NNFC_MSG_FIELD(vehicle_command_s, m)
NNFC_MSG_FORMAT(vehicle_command_s, "vehicle_command", NNFC_F(timestamp), NNFC_F(command), NNFC_F(param1),
                NNFC_F(param2), NNFC_F(param3), NNFC_F(param4), NNFC_F(param5), NNFC_F(param6), NNFC_F(param7),
                NNFC_F(source))
#undef NNFC_F
}  // namespace nnfc::msg
