// Body-rate PID (as PX4's): P on the rate error, D on the measured angular acceleration (no derivative
// kick on setpoint steps), I with anti-windup (frozen in the direction allocation reports saturated,
// faded for large errors, clamped). Output: angular acceleration setpoint, rad/s^2, body FRD; the module
// multiplies by the inertia (and adds the gyroscopic term) to get torque.
#pragma once
#include "core/math.h"

namespace nnfc::mc_control {

struct RateGains {
  core::Vec3 p{18.f, 18.f, 8.f}, i{10.f, 10.f, 4.f}, d{0.3f, 0.3f, 0.f};
  core::Vec3 integrator_limit{20.f, 20.f, 10.f};
};

class RateControl {
 public:
  void set_gains(const RateGains& g) { g_ = g; }
  void reset() { integral_ = core::Vec3{}; }
  // saturation: per axis from the last allocation (+1 positive demand not met, -1 negative, 0 fine).
  core::Vec3 update(const core::Vec3& rate, const core::Vec3& rate_sp, const core::Vec3& rate_derivative, float dt,
                    const int saturation[3], bool integrate);
  const core::Vec3& integral() const { return integral_; }

 private:
  RateGains g_;
  core::Vec3 integral_;
};

}  // namespace nnfc::mc_control
