// Quaternion attitude controller with reduced yaw authority (as PX4's, after Brescianini et al.): the
// tilt error is corrected at full gain, the yaw part only with MC_YAW_WEIGHT, so a large yaw error
// never costs roll/pitch tracking. Output: body rate setpoint (rad/s), limited per axis.
#pragma once
#include "core/math.h"

namespace nnfc::mc_control {

struct AttitudeGains {
  core::Vec3 p{6.5f, 6.5f, 2.8f};  // 1/s
  float yaw_weight = 0.4f;
  core::Vec3 rate_max{3.84f, 3.84f, 3.49f};  // rad/s
};

class AttitudeControl {
 public:
  void set_gains(const AttitudeGains& g) { g_ = g; }
  core::Vec3 update(const core::Quat& q, const core::Quat& q_sp, float yaw_rate_ff) const;

 private:
  AttitudeGains g_;
};

}  // namespace nnfc::mc_control
