// neural_control's parameters: the failsafe limits. THR_MDL_FAC is the vehicle's thrust curve, shared
// with mc_control (same definition, so the store keeps one).
#pragma once
#include "core/params.h"

namespace nnfc::neural_control {

inline constexpr core::ParamDef kParams[] = {
    {"NN_MAX_TILT", core::ParamType::Float, 60.f, 1.f, 180.f, "deg", "failsafe when the tilt exceeds this"},
    {"NN_MAX_POS_ERR", core::ParamType::Float, 2.5f, 0.1f, 100.f, "m", "failsafe when |setpoint - position| exceeds this"},
    {"NN_INF_BUDGET_US", core::ParamType::Int32, 1000.f, 1.f, 100000.f, "us", "failsafe when one inference takes longer"},
    {"THR_MDL_FAC", core::ParamType::Float, 0.f, 0.f, 1.f, "", "thrust curve: thrust = ((1-f) c + f c^2) max_thrust"},
};

}  // namespace nnfc::neural_control
