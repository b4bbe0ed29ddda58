// The commander's parameters (PX4's names) and their values as its modes read them.
#pragma once
#include "core/params.h"

namespace nnfc::commander {
using core::ParamType;
inline constexpr core::ParamDef kParams[] = {
    {"COM_DISARM_LAND", ParamType::Float, 2.f, 0.f, 20.f, "s",
     NNFC_PARAM_TEXT("disarm this long after landing (0: never)")},
    {"COM_DISARM_PRFLT", ParamType::Float, 10.f, 0.f, 60.f, "s",
     NNFC_PARAM_TEXT("disarm if no takeoff this long after arming (0: never)")},
    {"COM_OF_LOSS_T", ParamType::Float, 1.f, 0.f, 60.f, "s",
     NNFC_PARAM_TEXT("offboard setpoint timeout before failsafe")},
    {"MIS_TAKEOFF_ALT", ParamType::Float, 2.5f, 0.2f, 100.f, "m",
     NNFC_PARAM_TEXT("takeoff altitude when the command gives none")},
    {"MPC_TKO_SPEED", ParamType::Float, 1.5f, 0.1f, 5.f, "m/s", NNFC_PARAM_TEXT("takeoff climb rate")},
    {"MPC_LAND_SPEED", ParamType::Float, 0.7f, 0.1f, 3.f, "m/s", NNFC_PARAM_TEXT("landing descent rate")},
    {"COM_POS_FS_DELAY", ParamType::Int32, 1.f, 1.f, 100.f, "s",
     NNFC_PARAM_TEXT("position estimate stale this many seconds (beyond its 100 ms) before a classical mode descends")},
    // PX4's numbers (0..7); 6 Terminate and 7 Disarm are refused (out of range): see offboard_loss_lands().
    {"COM_OBL_RC_ACT", ParamType::Int32, 0.f, 0.f, 5.f, "",
     NNFC_PARAM_TEXT("setpoints lost (offboard, external mode): 0 position, 1 altitude, 2 stabilized, 3 return, "
                     "4 land, 5 hold (1, 2, 5: position mode; 3: land)")},
};

// COM_OBL_RC_ACT: what to do when offboard's or an external mode's setpoints stop for COM_OF_LOSS_T, in
// PX4's numbering: 0 Position mode (PX4's default), 1 Altitude mode, 2 Stabilized, 3 Return mode, 4 Land
// mode, 5 Hold mode, 6 Terminate, 7 Disarm. This commander has position (a hold without sticks) and land:
// 0, 5 and the pilot's modes 1, 2 (no sticks here: position holds the altitude too) fly position mode; 4
// and 3 (no return mode: the flight ends where it is) land. 6 and 7 would stop the motors in the air:
// outside the parameter's range here, so a set is refused as out of range.
enum OffboardLossAction : int32_t {
  kOblPosition = 0,
  kOblAltitude = 1,
  kOblStabilized = 2,
  kOblReturn = 3,
  kOblLand = 4,
  kOblHold = 5,
};
inline bool offboard_loss_lands(int32_t action) { return action == kOblLand || action == kOblReturn; }

// The values of kParams as the commander and its modes use them: read from the store when it changed
// (Commander::update_params), never looked up by name on a run.
struct Settings {
  float disarm_land = 0;                        // COM_DISARM_LAND, s
  float disarm_preflight = 0;                   // COM_DISARM_PRFLT, s
  float offboard_loss_t = 0;                    // COM_OF_LOSS_T, s
  float takeoff_altitude = 0;                   // MIS_TAKEOFF_ALT, m
  float takeoff_speed = 0;                      // MPC_TKO_SPEED, m/s
  float land_speed = 0;                         // MPC_LAND_SPEED, m/s
  float pos_fs_delay = 0;                       // COM_POS_FS_DELAY, s (PX4's INT32: whole seconds, 1..100)
  int32_t offboard_loss_action = kOblPosition;  // COM_OBL_RC_ACT
};
}  // namespace nnfc::commander
