#pragma once
#include "core/params.h"

namespace nnfc::estimator {
inline constexpr core::ParamDef kParams[] = {
    {"IMU_GYRO_CUTOFF", core::ParamType::Float, 40.f, 0.f, 1000.f, "Hz",
     NNFC_PARAM_TEXT("gyro low-pass cutoff for the control loops (0: off)")},
    {"IMU_DGYRO_CUTOFF", core::ParamType::Float, 30.f, 0.f, 1000.f, "Hz",
     NNFC_PARAM_TEXT("angular acceleration low-pass cutoff (D terms)")},
    {"IMU_GYRO_RATEMAX", core::ParamType::Int32, 650.f, 50.f, 8000.f, "Hz",
     NNFC_PARAM_TEXT("gyro rate the filters are designed for")},
};
}  // namespace nnfc::estimator
