#include "modules/estimator/hover_thrust_estimator.h"

#include <math.h>

#include "core/math.h"
#include "core/thrust_curve.h"

namespace nnfc::estimator {

void HoverThrustEstimator::configure(float tau_s, float range, const core::Airframe& airframe, float thr_mdl_fac) {
  // A parameter change in flight keeps the estimate (any parameter's change reaches here); the first
  // configuration and switching the estimator off start it at 1.
  const bool first = !(weight_n_ > 0.f);
  airframe_ = airframe;
  tau_ = tau_s > 0.f ? tau_s : 0.f;
  range_ = range;
  thr_mdl_fac_ = thr_mdl_fac;
  weight_n_ = airframe.mass * core::kGravity;
  if (first || !enabled()) reset();
}

void HoverThrustEstimator::reset() {
  delivered_n_ = modelled_n_ = weight_n_;  // ratio 1: the model's belief until flight says otherwise
  airborne_s_ = 0.f;
  ratio_ = 1.f;
}

void HoverThrustEstimator::update(const float accel_frd[3], const float* control, int num_controls, float dt,
                                  bool airborne) {
  if (!enabled() || !(dt > 0.f) || !isfinite(accel_frd[2])) return;
  const int n = num_controls < airframe_.num_motors ? num_controls : airframe_.num_motors;
  float modelled = 0.f;
  for (int i = 0; i < n; ++i) {
    if (!isfinite(control[i])) return;  // a motor off: not flying
    const core::Airframe::Motor& m = airframe_.motors[i];
    modelled -= m.max_thrust * core::command_to_thrust_fraction(control[i], thr_mdl_fac_) * m.axis[2];
  }
  if (!airborne || n == 0 || modelled < 0.3f * weight_n_) return;
  const float a = dt / (tau_ + dt);
  delivered_n_ += a * (-accel_frd[2] * airframe_.mass - delivered_n_);
  modelled_n_ += a * (modelled - modelled_n_);
  airborne_s_ += dt;
  ratio_ = core::clamp(delivered_n_ / modelled_n_, 1.f - range_, 1.f + range_);
}

float HoverThrustEstimator::hover_command() const {
  float up_per_command = 0.f;  // thrust along -z of all motors at command 1
  for (int i = 0; i < airframe_.num_motors; ++i)
    up_per_command -= airframe_.motors[i].max_thrust * airframe_.motors[i].axis[2];
  if (!(up_per_command > 0.f)) return NAN;
  return core::thrust_fraction_to_command(weight_n_ / (ratio_ * up_per_command), thr_mdl_fac_);
}

}  // namespace nnfc::estimator
