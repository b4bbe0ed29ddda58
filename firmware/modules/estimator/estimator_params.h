#pragma once
#include "core/params.h"
#include "core/thrust_curve.h"

namespace nnfc::estimator {
inline constexpr core::ParamDef kParams[] = {
    {"IMU_GYRO_CUTOFF", core::ParamType::Float, 40.f, 0.f, 1000.f, "Hz",
     NNFC_PARAM_TEXT("gyro low-pass cutoff for the control loops (0: off)")},
    {"IMU_DGYRO_CUTOFF", core::ParamType::Float, 30.f, 0.f, 1000.f, "Hz",
     NNFC_PARAM_TEXT("angular acceleration low-pass cutoff (D terms)")},
    {"IMU_GYRO_RATEMAX", core::ParamType::Int32, 650.f, 50.f, 8000.f, "Hz",
     NNFC_PARAM_TEXT("gyro rate the filters are designed for")},
    {"HTE_TAU", core::ParamType::Float, 1.f, 0.f, 30.f, "s",
     NNFC_PARAM_TEXT("hover thrust estimator time constant (0: off, thrust ratio 1)")},
    {"HTE_MOT_TAU", core::ParamType::Float, 0.02f, 0.f, 1.f, "s",
     NNFC_PARAM_TEXT("motor time constant the hover thrust estimator lags the commanded thrust by")},
    {"HTE_THR_RANGE", core::ParamType::Float, 0.4f, 0.f, 0.9f, "",
     NNFC_PARAM_TEXT("largest deviation of the estimated thrust ratio from 1")},
    {"EXF_TAU", core::ParamType::Float, 0.03f, 0.f, 10.f, "s",
     NNFC_PARAM_TEXT("external force estimate low-pass time constant (0: off, not published)")},
    core::kThrMdlFacParam,  // the thrust curve the estimator models the commands with
};
}  // namespace nnfc::estimator
