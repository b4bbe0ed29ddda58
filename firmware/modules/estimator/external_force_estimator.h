// External force estimator: the force on the vehicle besides gravity and its own thrust (gusts, drag, a
// tether's pull), world NED. The accelerometer measures (thrust + that force) / mass in body axes, so the
// force is mass x specific force minus the thrust delivered along -z body (the hover thrust estimator's
// motor model x its ratio), rotated into NED and low-passed with EXF_TAU. What it is for: the neural mode
// can lean a policy into it (NN_EXTF_K, neural_control.cpp); its accuracy is the accelerometer's bias
// times the mass (x500 SITL: ~0.1 N) and the motor model's (a few percent of the thrust while it changes).
#pragma once
#include "core/math.h"

namespace nnfc::estimator {

class ExternalForceEstimator {
 public:
  // tau_s <= 0: off (no estimate). A parameter change keeps the estimate.
  void configure(float tau_s, float mass_kg) {
    tau_ = tau_s > 0.f ? tau_s : 0.f;
    mass_ = mass_kg;
    if (!enabled()) reset();
  }
  void reset() {
    force_ = core::Vec3{};
    flying_s_ = 0.f;
  }
  // One accelerometer sample (body FRD specific force, m/s^2) at attitude q (body FRD -> NED), the thrust
  // delivered along -z body (N), dt s since the last sample. Not flying: back to zero.
  void update(const float accel_frd[3], const core::Quat& q, float thrust_n, float dt, bool flying) {
    if (!enabled() || !(dt > 0.f)) return;
    if (!flying || !(thrust_n > 0.f)) return reset();
    const core::Vec3 body{mass_ * accel_frd[0], mass_ * accel_frd[1], mass_ * accel_frd[2] + thrust_n};
    const core::Vec3 f = q.rotate(body);
    if (!(f.norm_squared() < 1e12f)) return;  // a NaN or absurd sample: skipped
    force_ = force_ + (f - force_) * (dt / (tau_ + dt));
    flying_s_ += dt;
  }
  bool enabled() const { return tau_ > 0.f; }
  bool valid() const { return enabled() && flying_s_ >= 3.f * tau_; }
  const core::Vec3& force() const { return force_; }  // N, world NED

 private:
  float tau_ = 0.f, mass_ = 0.f, flying_s_ = 0.f;
  core::Vec3 force_{};
};

}  // namespace nnfc::estimator
