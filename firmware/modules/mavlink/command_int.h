// COMMAND_INT (75) as COMMAND_LONG, the way PX4 takes it: x and y (1e-7 degrees in the global frames)
// become param5/param6 in degrees, z param7. NAV_TAKEOFF's altitude is z in the frame's terms: AMSL in
// MAV_FRAME_GLOBAL(_INT), above home in GLOBAL_RELATIVE_ALT(_INT) (param7 then AMSL: z + home_alt_amsl);
// other frames are refused. The link module and the HIL port both turn COMMAND_INT into COMMAND_LONG
// here and handle the result as the COMMAND_LONG it is.
#pragma once
#include <stdint.h>

#include "modules/mavlink/messages.h"

namespace nnfc::mavlink {

// False (with *why, *out unspecified) for a NAV_TAKEOFF in a frame that is not global.
inline bool command_long_from_int(const msg::CommandInt& c, float home_alt_amsl, msg::CommandLong* out,
                                  const char** why) {
  namespace fr = enums::mav_frame;
  msg::CommandLong& l = *out;
  l.target_system = c.target_system;
  l.target_component = c.target_component;
  l.command = c.command;
  l.confirmation = 0;
  l.param1 = c.param1, l.param2 = c.param2, l.param3 = c.param3, l.param4 = c.param4;
  l.param5 = static_cast<float>(c.x * 1e-7), l.param6 = static_cast<float>(c.y * 1e-7);
  l.param7 = c.z;
  if (c.command == enums::mav_cmd::kNavTakeoff) {
    const bool amsl = c.frame == fr::kGlobal || c.frame == fr::kGlobalInt;
    const bool relative = c.frame == fr::kGlobalRelativeAlt || c.frame == fr::kGlobalRelativeAltInt;
    if (!amsl && !relative) {
      *why = "COMMAND_INT NAV_TAKEOFF: frame not global";
      return false;
    }
    if (relative) l.param7 = c.z + home_alt_amsl;
  }
  return true;
}

}  // namespace nnfc::mavlink
