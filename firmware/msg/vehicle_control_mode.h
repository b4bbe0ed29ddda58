// Which controllers run, set by the commander from the active flight mode. mc_control runs the stages
// whose flags are set; a mode that drives the motors itself (the neural mode) clears them all and its
// module acts while nav_state equals the id its mode got when it registered.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_control_mode_s {
  uint64_t timestamp;
  uint8_t nav_state;  // id of the active flight mode (commander's registry)
  bool flag_armed;
  bool flag_control_position_enabled;
  bool flag_control_velocity_enabled;
  bool flag_control_attitude_enabled;
  bool flag_control_rates_enabled;
  bool flag_control_allocation_enabled;  // mc_control publishes actuator_motors
  bool flag_external_setpoint;           // setpoints come from a mission module, not from the mode
};
#define NNFC_F(m) NNFC_MSG_FIELD(vehicle_control_mode_s, m)
NNFC_MSG_FORMAT(vehicle_control_mode_s, "vehicle_control_mode", NNFC_F(timestamp), NNFC_F(nav_state),
                NNFC_F(flag_armed), NNFC_F(flag_control_position_enabled), NNFC_F(flag_control_velocity_enabled),
                NNFC_F(flag_control_attitude_enabled), NNFC_F(flag_control_rates_enabled),
                NNFC_F(flag_control_allocation_enabled), NNFC_F(flag_external_setpoint))
#undef NNFC_F
}  // namespace nnfc::msg
