// Policy action -> motor command (CONVENTIONS.md). The action a in [-1, 1] (clipped) is a thrust in
// newtons, T = (a + 1) / 2 (T_max - T_min) + T_min (the policy's action spec), and the vehicle's thrust
// curve (THR_MDL_FAC form: T / T_max_motor = (1 - f) c + f c^2) turns it into the normalized command c,
// clamped to [0, 1]. Unlike PX4's fixed RPM mapping (PX4 issue #28417) the command never leaves [0, 1].
#pragma once
#include <math.h>

namespace nnfc::neural_control {

inline float clip(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

struct ThrustSpec {
  float t_min_n = 0.f;  // action -1
  float t_max_n = 8.f;  // action +1 (Aerial Gym X500: 0..8 N)
};

inline float action_to_thrust(float action, const ThrustSpec& spec) {
  const float a = clip(action, -1.f, 1.f);
  return (a + 1.f) * 0.5f * (spec.t_max_n - spec.t_min_n) + spec.t_min_n;
}

// Inverse of the thrust curve. c = 2u / (b + sqrt(b^2 + 4 f u)) with b = 1 - f is the root of
// f c^2 + b c - u = 0 in [0, 1] without the cancellation of the textbook form when f -> 0.
inline float thrust_to_command(float thrust_n, float max_thrust_n, float thr_mdl_fac) {
  const float u = clip(thrust_n / max_thrust_n, 0.f, 1.f);
  if (!(u > 0.f)) return 0.f;  // also NaN -> 0
  const float b = 1.f - thr_mdl_fac;
  return clip(2.f * u / (b + sqrtf(b * b + 4.f * thr_mdl_fac * u)), 0.f, 1.f);
}

}  // namespace nnfc::neural_control
