// neural_control's parameters: the safety envelope's limits (envelope.h; the reasoning behind each
// default is in README.md beside this file) and the inference budget. THR_MDL_FAC is the vehicle's
// thrust curve (core::kThrMdlFacParam, shared with mc_control and the estimator: the store keeps one).
#pragma once
#include "core/params.h"
#include "core/thrust_curve.h"

namespace nnfc::neural_control {

using core::ParamType;
inline constexpr core::ParamDef kParams[] = {
    {"NN_MAX_TILT", ParamType::Float, 65.f, 1.f, 180.f, "deg",
     NNFC_PARAM_TEXT("failsafe when the predicted tilt (where the cascade stops the rotation) exceeds this")},
    {"NN_ATT_REACT_T", ParamType::Float, 0.04f, 0.f, 1.f, "s",
     NNFC_PARAM_TEXT("reaction time in the tilt prediction (motor lag, rate loop)")},
    {"NN_ANG_BRAKE", ParamType::Float, 6000.f, 100.f, 100000.f, "deg/s^2",
     NNFC_PARAM_TEXT("angular deceleration the cascade is counted on to stop a rotation")},
    {"NN_LEVEL_RATE", ParamType::Float, 150.f, 10.f, 2000.f, "deg/s",
     NNFC_PARAM_TEXT("rate the cascade is counted on to level the vehicle at (at most MC_ROLLRATE_MAX)")},
    {"NN_MAX_RATE", ParamType::Float, 500.f, 10.f, 2000.f, "deg/s",
     NNFC_PARAM_TEXT("failsafe when the roll/pitch rate exceeds this")},
    {"NN_MAX_YAW_RATE", ParamType::Float, 400.f, 10.f, 2000.f, "deg/s",
     NNFC_PARAM_TEXT("failsafe when the yaw rate exceeds this")},
    {"NN_MAX_SPEED", ParamType::Float, 4.f, 0.1f, 50.f, "m/s", NNFC_PARAM_TEXT("failsafe when the speed exceeds this")},
    {"NN_MAX_POS_ERR", ParamType::Float, 2.5f, 0.1f, 100.f, "m",
     NNFC_PARAM_TEXT("failsafe when the predicted stop point is farther than this from the setpoint")},
    {"NN_MIN_HGT", ParamType::Float, 0.5f, 0.f, 100.f, "m",
     NNFC_PARAM_TEXT("failsafe when the predicted stop point is lower than this above the takeoff point")},
    {"NN_REACT_T", ParamType::Float, 0.15f, 0.f, 1.f, "s",
     NNFC_PARAM_TEXT("reaction time in the stop prediction (latency, motor lag, cascade)")},
    {"NN_BRAKE_ACC", ParamType::Float, 5.f, 0.5f, 50.f, "m/s^2",
     NNFC_PARAM_TEXT("deceleration the cascade is counted on to stop the vehicle")},
    {"NN_THR_MIN", ParamType::Float, 0.3f, 0.f, 1.f, "",
     NNFC_PARAM_TEXT("failsafe when the thrust command stays below this x hover")},
    {"NN_THR_MAX", ParamType::Float, 1.8f, 1.f, 10.f, "",
     NNFC_PARAM_TEXT("failsafe when the thrust command stays above this x hover")},
    {"NN_THR_TIME", ParamType::Float, 0.3f, 0.f, 10.f, "s",
     NNFC_PARAM_TEXT("how long the thrust may stay outside NN_THR_MIN..MAX")},
    {"NN_INF_BUDGET_US", ParamType::Int32, 1000.f, 1.f, 100000.f, "us",
     NNFC_PARAM_TEXT("failsafe when one inference takes longer (SITL: modeled target time)")},
    {"NN_YAW_SLEW", ParamType::Float, 90.f, 0.f, 3600.f, "deg/s",
     NNFC_PARAM_TEXT("the heading the policy holds follows the setpoint yaw at most this fast (0: at once)")},
    {"NN_EXTF_K", ParamType::Float, -1.f, -1.f, 100.f, "1/s^2",
     NNFC_PARAM_TEXT("lean into the external force estimate with this stiffness (-1: the policy's, 0: off)")},
    {"NN_EXTF_TILT", ParamType::Float, -1.f, -1.f, 2.f, "",
     NNFC_PARAM_TEXT("tilt the attitude the policy sees into this x the force estimate (-1: the policy's, 0: off)")},
    core::kThrMdlFacParam,
};

}  // namespace nnfc::neural_control
