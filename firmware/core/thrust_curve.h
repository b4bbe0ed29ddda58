// The one thrust curve of the project (CONVENTIONS.md), used by the neural mode (action -> motor command),
// the classical cascade's control allocation (motor thrust -> command), the trainer (learn/: action ->
// thrust), the simulator's motor model and sysid/ (sim/motor_model.h, in double) and the PX4 export's fit
// (export/px4_export.cpp). Freestanding, header-only.
//
// A policy action a in [-1, 1] (clipped) is a thrust in newtons, T = (a + 1) / 2 (T_max - T_min) + T_min
// (the policy's action spec). A motor's thrust curve in THR_MDL_FAC form is T / T_max_motor = (1 - f) c + f c^2
// for the normalized command c in [0, 1]; its inverse turns a thrust back into c, clamped to [0, 1].
// Unlike PX4's fixed RPM mapping (PX4 issue #28417) the command never leaves [0, 1].
// The curve and its inverse are templates over float (firmware) and double (host simulator): the same
// expressions, evaluated in the argument type.
#pragma once
#include <math.h>

#include "core/params.h"

namespace nnfc::core {

// THR_MDL_FAC, the curve's factor f as the firmware parameter (PX4's name): the one definition that every
// module mapping thrust through the curve registers (the store keeps one entry for identical ones).
inline constexpr ParamDef kThrMdlFacParam = {"THR_MDL_FAC",
                                             ParamType::Float,
                                             0.f,
                                             0.f,
                                             1.f,
                                             "",
                                             NNFC_PARAM_TEXT("thrust curve: thrust = ((1-f) c + f c^2) max_thrust")};

namespace detail {
inline float curve_sqrt(float x) { return sqrtf(x); }
inline double curve_sqrt(double x) { return sqrt(x); }
template <typename T>
inline T clamp01(T x) {
  return x < T(0) ? T(0) : (x > T(1) ? T(1) : x);
}
}  // namespace detail

// Per-motor thrust (N) for an action clipped to [-1, 1]: -1 -> t_min_n, +1 -> t_max_n.
inline float action_to_thrust(float action, float t_min_n, float t_max_n) {
  const float a = action < -1.f ? -1.f : (action > 1.f ? 1.f : action);
  return (a + 1.f) * 0.5f * (t_max_n - t_min_n) + t_min_n;
}

// The curve: the fraction of a motor's maximum thrust at command c (clamped to [0, 1]) for THR_MDL_FAC f.
template <typename T>
inline T command_to_thrust_fraction(T c, T f) {
  c = detail::clamp01(c);
  return (T(1) - f) * c + f * c * c;
}

// Its inverse: the command giving fraction u of the maximum thrust (u clamped to [0, 1], NaN -> 0), in
// [0, 1]. c = 2u / (b + sqrt(b^2 + 4 f u)) with b = 1 - f is the root of f c^2 + b c - u = 0 in [0, 1],
// written without the cancellation of the textbook form when f -> 0 (f = 0 gives c = u exactly).
template <typename T>
inline T thrust_fraction_to_command(T u, T f) {
  u = u > T(1) ? T(1) : u;
  if (!(u > T(0))) return T(0);  // also NaN
  const T b = T(1) - f;
  return detail::clamp01(T(2) * u / (b + detail::curve_sqrt(b * b + T(4) * f * u)));
}

// Newtons -> command for a motor of max_thrust_n.
template <typename T>
inline T thrust_to_command(T thrust_n, T max_thrust_n, T thr_mdl_fac) {
  return thrust_fraction_to_command(thrust_n / max_thrust_n, thr_mdl_fac);
}

}  // namespace nnfc::core
