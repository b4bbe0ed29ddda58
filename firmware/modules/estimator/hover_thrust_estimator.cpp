#include "modules/estimator/hover_thrust_estimator.h"

#include <math.h>

#include "core/math.h"
#include "core/thrust_curve.h"

namespace nnfc::estimator {

void HoverThrustEstimator::configure(float tau_s, float range, const core::Airframe& airframe, float thr_mdl_fac,
                                     float motor_tau_s) {
  // A parameter change in flight keeps the estimate (any parameter's change reaches here); the first
  // configuration and switching the estimator off start it at 1.
  const bool first = !(weight_n_ > 0.f);
  airframe_ = airframe;
  tau_ = tau_s > 0.f ? tau_s : 0.f;
  range_ = range;
  thr_mdl_fac_ = thr_mdl_fac;
  motor_tau_ = motor_tau_s > 0.f ? motor_tau_s : 0.f;
  weight_n_ = airframe.mass * core::kGravity;
  if (first || !enabled()) reset();
}

void HoverThrustEstimator::reset() {
  delivered_n_ = modelled_n_ = weight_n_;  // ratio 1: the model's belief until flight says otherwise
  airborne_s_ = 0.f;
  ratio_ = 1.f;
  motors_started_ = false;
  modelled_now_n_ = 0.f;
}

void HoverThrustEstimator::update(const float accel_frd[3], const float* control, int num_controls, float dt,
                                  bool airborne) {
  if (!(dt > 0.f) || !isfinite(accel_frd[2])) return;
  const int n = num_controls < airframe_.num_motors ? num_controls : airframe_.num_motors;
  modelled_now_n_ = 0.f;
  for (int i = 0; i < n; ++i)
    if (!isfinite(control[i])) {
      motors_started_ = false;  // a motor off: not flying
      return;
    }
  const float lag = motor_tau_ > 0.f ? dt / (motor_tau_ + dt) : 1.f;
  float modelled = 0.f;
  for (int i = 0; i < n; ++i) {
    const core::Airframe::Motor& m = airframe_.motors[i];
    const float asked = m.max_thrust * core::command_to_thrust_fraction(control[i], thr_mdl_fac_);
    motor_n_[i] = motors_started_ ? motor_n_[i] + lag * (asked - motor_n_[i]) : asked;
    modelled -= motor_n_[i] * m.axis[2];
  }
  motors_started_ = true;
  modelled_now_n_ = modelled;
  if (!enabled() || !airborne || n == 0 || modelled < 0.3f * weight_n_) return;
  // Near hover only (the thrust delivered within kHoverBand of the weight): in a manoeuvre the motors'
  // lag and the drag move the ratio by percents, which would then reach the policy as a disturbance.
  const float delivered = -accel_frd[2] * airframe_.mass;
  if (!(fabsf(delivered - weight_n_) <= kHoverBand * weight_n_)) return;
  const float a = dt / (tau_ + dt);
  delivered_n_ += a * (delivered - delivered_n_);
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
