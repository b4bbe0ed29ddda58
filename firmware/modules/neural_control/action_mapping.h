// Policy action -> motor command: the policy's action spec (ThrustSpec) on the one thrust curve of
// core/thrust_curve.h (action -> newtons -> normalized command in [0, 1]). The newtons are the model
// vehicle's; the hover thrust estimate (msg/hover_thrust_estimate.h) scales them to the vehicle flown.
#pragma once
#include "core/thrust_curve.h"

namespace nnfc::neural_control {

struct ThrustSpec {
  float t_min_n = 0.f;  // action -1
  float t_max_n = 8.f;  // action +1 (Aerial Gym X500: 0..8 N)
};

inline float action_to_thrust(float action, const ThrustSpec& spec) {
  return core::action_to_thrust(action, spec.t_min_n, spec.t_max_n);
}

// Newtons to command per newton of the policy's, from the hover thrust estimate's thrust_ratio: 1 / ratio,
// or 1 where there is no estimate (0: the topic never published) or it is not a number.
inline float thrust_scale_of_ratio(float thrust_ratio) { return thrust_ratio > 0.f ? 1.f / thrust_ratio : 1.f; }

}  // namespace nnfc::neural_control
