// Policy action -> motor command: the policy's action spec (ThrustSpec) on the one thrust curve of
// core/thrust_curve.h (action -> newtons -> normalized command in [0, 1]).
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

}  // namespace nnfc::neural_control
