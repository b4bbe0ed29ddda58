// mc_control's parameters. PX4 names; the loops work in physical units so that one set of gains carries
// across airframes of different size: the velocity loop outputs acceleration (m/s^2, as PX4), the rate
// loop outputs angular acceleration (rad/s^2; PX4: normalized torque), converted with the airframe's
// inertia and mass. Per-robot values live in configs/params/<robot>.yaml.
#pragma once
#include "core/params.h"
#include "core/thrust_curve.h"

namespace nnfc::mc_control {

using core::ParamDef;
using core::ParamType;
constexpr ParamType F = ParamType::Float;

inline constexpr ParamDef kParams[] = {
    // position loop
    {"MPC_XY_P", F, 0.95f, 0.f, 5.f, "1/s", NNFC_PARAM_TEXT("horizontal position gain")},
    {"MPC_Z_P", F, 1.0f, 0.f, 5.f, "1/s", NNFC_PARAM_TEXT("vertical position gain")},
    {"MPC_XY_VEL_MAX", F, 5.f, 0.f, 20.f, "m/s", NNFC_PARAM_TEXT("horizontal velocity limit")},
    {"MPC_Z_VEL_MAX_UP", F, 3.f, 0.f, 8.f, "m/s", NNFC_PARAM_TEXT("climb rate limit")},
    {"MPC_Z_VEL_MAX_DN", F, 1.5f, 0.f, 4.f, "m/s", NNFC_PARAM_TEXT("descent rate limit")},
    // velocity loop
    {"MPC_XY_VEL_P_ACC", F, 3.0f, 0.f, 15.f, "1/s",
     NNFC_PARAM_TEXT("horizontal velocity P (m/s^2 per m/s); 3 damps the 1.4 m square steps (PX4: 1.8)")},
    {"MPC_XY_VEL_I_ACC", F, 0.4f, 0.f, 60.f, "1/s^2", NNFC_PARAM_TEXT("horizontal velocity I")},
    {"MPC_XY_VEL_D_ACC", F, 0.2f, 0.f, 2.f, "", NNFC_PARAM_TEXT("horizontal velocity D (on measured acceleration)")},
    {"MPC_Z_VEL_P_ACC", F, 4.0f, 0.f, 15.f, "1/s", NNFC_PARAM_TEXT("vertical velocity P")},
    {"MPC_Z_VEL_I_ACC", F, 2.0f, 0.f, 60.f, "1/s^2", NNFC_PARAM_TEXT("vertical velocity I")},
    {"MPC_Z_VEL_D_ACC", F, 0.0f, 0.f, 2.f, "", NNFC_PARAM_TEXT("vertical velocity D")},
    {"MPC_TILTMAX_AIR", F, 45.f, 1.f, 89.f, "deg", NNFC_PARAM_TEXT("tilt limit")},
    {"MPC_THR_MIN", F, 0.08f, 0.f, 0.5f, "",
     NNFC_PARAM_TEXT("minimum collective thrust, fraction of the airframe's total")},
    {"MPC_THR_MAX", F, 1.0f, 0.f, 1.f, "",
     NNFC_PARAM_TEXT("maximum collective thrust, fraction of the airframe's total")},
    {"MPC_THR_XY_MARG", F, 0.3f, 0.f, 0.5f, "",
     NNFC_PARAM_TEXT("thrust margin kept for horizontal control at full thrust")},
    // attitude loop
    {"MC_ROLL_P", F, 6.5f, 0.f, 20.f, "1/s", NNFC_PARAM_TEXT("roll attitude gain")},
    {"MC_PITCH_P", F, 6.5f, 0.f, 20.f, "1/s", NNFC_PARAM_TEXT("pitch attitude gain")},
    {"MC_YAW_P", F, 2.8f, 0.f, 10.f, "1/s", NNFC_PARAM_TEXT("yaw attitude gain")},
    {"MC_YAW_WEIGHT", F, 0.4f, 0.f, 1.f, "",
     NNFC_PARAM_TEXT("yaw weight in the attitude error (reduced yaw authority)")},
    {"MC_ROLLRATE_MAX", F, 220.f, 0.f, 1800.f, "deg/s", NNFC_PARAM_TEXT("roll rate limit")},
    {"MC_PITCHRATE_MAX", F, 220.f, 0.f, 1800.f, "deg/s", NNFC_PARAM_TEXT("pitch rate limit")},
    {"MC_YAWRATE_MAX", F, 200.f, 0.f, 1800.f, "deg/s", NNFC_PARAM_TEXT("yaw rate limit")},
    // rate loop (outputs angular acceleration, rad/s^2)
    {"MC_ROLLRATE_P", F, 18.f, 0.f, 200.f, "1/s", NNFC_PARAM_TEXT("roll rate P (rad/s^2 per rad/s)")},
    {"MC_ROLLRATE_I", F, 10.f, 0.f, 500.f, "1/s^2", NNFC_PARAM_TEXT("roll rate I")},
    {"MC_ROLLRATE_D", F, 0.3f, 0.f, 5.f, "", NNFC_PARAM_TEXT("roll rate D (on measured angular acceleration)")},
    {"MC_RR_INT_LIM", F, 20.f, 0.f, 500.f, "rad/s^2", NNFC_PARAM_TEXT("roll rate integrator limit")},
    {"MC_PITCHRATE_P", F, 18.f, 0.f, 200.f, "1/s", NNFC_PARAM_TEXT("pitch rate P")},
    {"MC_PITCHRATE_I", F, 10.f, 0.f, 500.f, "1/s^2", NNFC_PARAM_TEXT("pitch rate I")},
    {"MC_PITCHRATE_D", F, 0.3f, 0.f, 5.f, "", NNFC_PARAM_TEXT("pitch rate D")},
    {"MC_PR_INT_LIM", F, 20.f, 0.f, 500.f, "rad/s^2", NNFC_PARAM_TEXT("pitch rate integrator limit")},
    {"MC_YAWRATE_P", F, 8.f, 0.f, 200.f, "1/s", NNFC_PARAM_TEXT("yaw rate P")},
    {"MC_YAWRATE_I", F, 4.f, 0.f, 500.f, "1/s^2", NNFC_PARAM_TEXT("yaw rate I")},
    {"MC_YAWRATE_D", F, 0.f, 0.f, 5.f, "", NNFC_PARAM_TEXT("yaw rate D")},
    {"MC_YR_INT_LIM", F, 10.f, 0.f, 500.f, "rad/s^2", NNFC_PARAM_TEXT("yaw rate integrator limit")},
    // control allocation
    core::kThrMdlFacParam,
};

}  // namespace nnfc::mc_control
