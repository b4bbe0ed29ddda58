// Board wiring: tells the link every mode of the commander's registry with its PX4 custom_mode
// (px4_modes.h). Built-in modes by name; modes without a PX4 counterpart (external, the neural mode)
// become AUTO.EXTERNAL1, EXTERNAL2, ... in registry order. Call after every mode is registered.
#pragma once
#include "modules/commander/commander.h"
#include "modules/mavlink/link.h"

namespace nnfc::mavlink {

// Returns how many modes the link got.
inline int add_commander_modes(Link& link, const commander::Commander& commander) {
  int external = 0;
  for (int id = 0; id < commander.mode_count(); ++id) {
    const char* name = commander.mode(id).name();
    uint32_t custom = px4::builtin_custom_mode(name);
    if (custom == 0) custom = px4::external_custom_mode(external++);
    if (custom != 0) link.add_mode(static_cast<uint8_t>(id), name, custom);
  }
  return link.mode_count();
}

}  // namespace nnfc::mavlink
