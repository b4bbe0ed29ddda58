// The takeoff point (PX4's home_position, local frame only): where the vehicle was when it armed.
// Published by the commander at arming; modules that keep a floor above it (the neural envelope) read it.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct home_position_s {
  uint64_t timestamp;
  float x, y, z;  // m, NED (vehicle_local_position at arming)
};
#define NNFC_F(m) NNFC_MSG_FIELD(home_position_s, m)
NNFC_MSG_FORMAT(home_position_s, "home_position", NNFC_F(timestamp), NNFC_F(x), NNFC_F(y), NNFC_F(z))
#undef NNFC_F
}  // namespace nnfc::msg
