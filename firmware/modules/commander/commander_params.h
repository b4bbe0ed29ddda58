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
};

// The values of kParams as the commander and its modes use them: read from the store when it changed
// (Commander::update_params), never looked up by name on a run.
struct Settings {
  float disarm_land = 0;       // COM_DISARM_LAND, s
  float disarm_preflight = 0;  // COM_DISARM_PRFLT, s
  float offboard_loss_t = 0;   // COM_OF_LOSS_T, s
  float takeoff_altitude = 0;  // MIS_TAKEOFF_ALT, m
  float takeoff_speed = 0;     // MPC_TKO_SPEED, m/s
  float land_speed = 0;        // MPC_LAND_SPEED, m/s
  float pos_fs_delay = 0;      // COM_POS_FS_DELAY, s (PX4's INT32: whole seconds, 1..100)
};
}  // namespace nnfc::commander
