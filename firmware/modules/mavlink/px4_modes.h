// PX4's flight-mode encoding in HEARTBEAT.custom_mode (numbers from PX4's px4_custom_mode.h, facts
// only): the main mode in bits 16..23, the sub mode (AUTO's) in bits 24..31. nnfc's modes map by name:
// position -> POSCTL, offboard -> OFFBOARD, takeoff -> AUTO.TAKEOFF, land and descend (the failsafe without
// position) -> AUTO.LAND (as PX4 reports its Descend), and the k-th external mode (the neural mode
// first) -> AUTO.EXTERNAL1 + k, as PX4 announces external modes.
#pragma once
#include <stdint.h>
#include <string.h>

#include "modules/mavlink/messages.h"  // enums::mav_standard_mode (MAVLink's numbers, generated)

namespace nnfc::mavlink::px4 {

enum MainMode : uint8_t {
  kMainManual = 1,
  kMainAltctl = 2,
  kMainPosctl = 3,
  kMainAuto = 4,
  kMainAcro = 5,
  kMainOffboard = 6,
  kMainStabilized = 7,
};
enum AutoSubMode : uint8_t {
  kAutoReady = 1,
  kAutoTakeoff = 2,
  kAutoLoiter = 3,
  kAutoMission = 4,
  kAutoRtl = 5,
  kAutoLand = 6,
  kAutoExternal1 = 11,  // .. EXTERNAL8 = 18
};
inline constexpr int kMaxExternalModes = 8;

constexpr uint32_t custom_mode(uint8_t main, uint8_t sub = 0) {
  return static_cast<uint32_t>(main) << 16 | static_cast<uint32_t>(sub) << 24;
}
constexpr uint8_t main_mode(uint32_t custom) { return static_cast<uint8_t>(custom >> 16); }
constexpr uint8_t sub_mode(uint32_t custom) { return static_cast<uint8_t>(custom >> 24); }

// The custom_mode of a built-in nnfc mode by name; 0 if it has no PX4 counterpart.
inline uint32_t builtin_custom_mode(const char* name) {
  if (strcmp(name, "position") == 0) return custom_mode(kMainPosctl);
  if (strcmp(name, "offboard") == 0) return custom_mode(kMainOffboard);
  if (strcmp(name, "takeoff") == 0) return custom_mode(kMainAuto, kAutoTakeoff);
  if (strcmp(name, "land") == 0) return custom_mode(kMainAuto, kAutoLand);
  if (strcmp(name, "descend") == 0) return custom_mode(kMainAuto, kAutoLand);  // as PX4 reports its Descend
  return 0;
}
// The k-th external mode (0-based): AUTO.EXTERNAL(k+1); 0 beyond EXTERNAL8.
constexpr uint32_t external_custom_mode(int k) {
  return k >= 0 && k < kMaxExternalModes ? custom_mode(kMainAuto, static_cast<uint8_t>(kAutoExternal1 + k)) : 0;
}
// MAVLink's MAV_STANDARD_MODE of a PX4 custom_mode, for AVAILABLE_MODES / CURRENT_MODE (NON_STANDARD: none).
inline uint8_t standard_mode(uint32_t custom) {
  namespace sm = enums::mav_standard_mode;
  if (custom == custom_mode(kMainPosctl)) return sm::kPositionHold;
  if (custom == custom_mode(kMainAuto, kAutoTakeoff)) return sm::kTakeoff;
  if (custom == custom_mode(kMainAuto, kAutoLand)) return sm::kLand;
  return sm::kNonStandard;
}

}  // namespace nnfc::mavlink::px4
