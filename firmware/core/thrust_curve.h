// The one thrust curve of the project (CONVENTIONS.md), used by the neural mode (action -> motor command),
// the classical cascade's control allocation (motor thrust -> command) and the trainer (learn/: action ->
// thrust). Freestanding, header-only.
//
// A policy action a in [-1, 1] (clipped) is a thrust in newtons, T = (a + 1) / 2 (T_max - T_min) + T_min
// (the policy's action spec). A motor's thrust curve in THR_MDL_FAC form is T / T_max_motor = (1 - f) c + f c^2
// for the normalized command c in [0, 1]; its inverse turns a thrust back into c, clamped to [0, 1].
// Unlike PX4's fixed RPM mapping (PX4 issue #28417) the command never leaves [0, 1].
#pragma once
#include <math.h>

namespace nnfc::core {

// Per-motor thrust (N) for an action clipped to [-1, 1]: -1 -> t_min_n, +1 -> t_max_n.
inline float action_to_thrust(float action, float t_min_n, float t_max_n) {
  const float a = action < -1.f ? -1.f : (action > 1.f ? 1.f : action);
  return (a + 1.f) * 0.5f * (t_max_n - t_min_n) + t_min_n;
}

// The curve: the fraction of a motor's maximum thrust at command c (clamped to [0, 1]) for THR_MDL_FAC f.
inline float command_to_thrust_fraction(float c, float f) {
  c = c < 0.f ? 0.f : (c > 1.f ? 1.f : c);
  return (1.f - f) * c + f * c * c;
}

// Its inverse: the command giving fraction u of the maximum thrust (u clamped to [0, 1], NaN -> 0), in
// [0, 1]. c = 2u / (b + sqrt(b^2 + 4 f u)) with b = 1 - f is the root of f c^2 + b c - u = 0 in [0, 1],
// written without the cancellation of the textbook form when f -> 0 (f = 0 gives c = u exactly).
inline float thrust_fraction_to_command(float u, float f) {
  u = u > 1.f ? 1.f : u;
  if (!(u > 0.f)) return 0.f;  // also NaN
  const float b = 1.f - f;
  const float c = 2.f * u / (b + sqrtf(b * b + 4.f * f * u));
  return c < 0.f ? 0.f : (c > 1.f ? 1.f : c);
}

// Newtons -> command for a motor of max_thrust_n.
inline float thrust_to_command(float thrust_n, float max_thrust_n, float thr_mdl_fac) {
  return thrust_fraction_to_command(thrust_n / max_thrust_n, thr_mdl_fac);
}

}  // namespace nnfc::core
