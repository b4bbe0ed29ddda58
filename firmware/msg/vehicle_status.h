// Commander's state: arming, active flight mode (id and name), failsafe and its reason.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct vehicle_status_s {
  static constexpr uint8_t kArmingStateDisarmed = 1;  // PX4's values
  static constexpr uint8_t kArmingStateArmed = 2;
  uint64_t timestamp;
  uint64_t armed_time;           // us, 0 when disarmed
  uint64_t nav_state_timestamp;  // us, when the current mode was entered
  uint8_t arming_state;
  uint8_t nav_state;  // flight mode id
  bool failsafe;      // the current mode was entered by a failsafe
  bool pre_flight_checks_pass;
  bool landed;
  char nav_state_name[16];
  char failsafe_reason[48];  // why the last failsafe happened ("" if none)
};
#define NNFC_F(m) NNFC_MSG_FIELD(vehicle_status_s, m)
NNFC_MSG_FORMAT(vehicle_status_s, "vehicle_status", NNFC_F(timestamp), NNFC_F(armed_time), NNFC_F(nav_state_timestamp),
                NNFC_F(arming_state), NNFC_F(nav_state), NNFC_F(failsafe), NNFC_F(pre_flight_checks_pass),
                NNFC_F(landed), NNFC_F(nav_state_name), NNFC_F(failsafe_reason))
#undef NNFC_F
}  // namespace nnfc::msg
