#pragma once
#include "core/params.h"

namespace nnfc::commander {
using core::ParamType;
inline constexpr core::ParamDef kParams[] = {
    {"COM_DISARM_LAND", ParamType::Float, 2.f, 0.f, 20.f, "s", "disarm this long after landing (0: never)"},
    {"COM_DISARM_PRFLT", ParamType::Float, 10.f, 0.f, 60.f, "s", "disarm if no takeoff this long after arming (0: never)"},
    {"COM_OF_LOSS_T", ParamType::Float, 1.f, 0.f, 60.f, "s", "offboard setpoint timeout before failsafe"},
    {"MIS_TAKEOFF_ALT", ParamType::Float, 2.5f, 0.2f, 100.f, "m", "takeoff altitude when the command gives none"},
    {"MPC_TKO_SPEED", ParamType::Float, 1.5f, 0.1f, 5.f, "m/s", "takeoff climb rate"},
    {"MPC_LAND_SPEED", ParamType::Float, 0.7f, 0.1f, 3.f, "m/s", "landing descent rate"},
};
}  // namespace nnfc::commander
