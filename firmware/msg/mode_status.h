// What a module that flies a flight mode itself (the neural mode) tells the commander about that mode:
// whether it may be entered, and whether the module stopped flying (a fault: the commander fails over to
// position mode with `reason` as the failsafe reason). Published when it changes; the commander keeps
// the latest one per mode id, so it never calls into the module.
#pragma once
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::msg {
struct mode_status_s {
  uint64_t timestamp;
  float min_height;   // m above the takeoff point; entry is refused below it (0: anywhere)
  uint8_t nav_state;  // the mode's id (Commander::register_external_mode)
  bool ready;         // the module can fly the mode (e.g. a verified policy is loaded)
  bool fault;         // the module stopped flying the mode it was in
  char reason[64];    // why not ready, or the fault ("" otherwise)
};
#define NNFC_F(m) NNFC_MSG_FIELD(mode_status_s, m)
NNFC_MSG_FORMAT(mode_status_s, "mode_status", NNFC_F(timestamp), NNFC_F(min_height), NNFC_F(nav_state), NNFC_F(ready),
                NNFC_F(fault), NNFC_F(reason))
#undef NNFC_F
}  // namespace nnfc::msg
