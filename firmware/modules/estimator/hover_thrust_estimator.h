// Hover thrust estimator: the thrust the motors deliver per newton the airframe's thrust model predicts
// for the commands sent, relative to the airframe's mass (msg/hover_thrust_estimate.h). In flight the
// accelerometer's specific force along the thrust axis times the airframe mass is the thrust delivered
// (plus body-z drag, wind and the accelerometer's bias: small here); the commands through max_thrust and
// THR_MDL_FAC, each lagged by the motors' time constant (HTE_MOT_TAU), give the thrust modelled. Both are
// low-passed with one time constant (HTE_TAU), from samples near hover. Without the motor lag the ratio
// dipped 1.5% at each of the square's corners (the thrust asked for arrives tens of ms later); with it,
// 0.7%. It starts at 1 and glides to the measured value, so a consumer can apply it from the first sample
// without a step. PX4's mc_hover_thrust_estimator estimates the same quantity as a hover command (a
// Kalman filter on vertical acceleration); the ratio is what the neural mode's newton actions need:
// divided by it they fly the vehicle of the airframe the policy was trained for.
#pragma once
#include "core/airframe.h"

namespace nnfc::estimator {

class HoverThrustEstimator {
 public:
  // tau_s <= 0: off (the ratio stays 1). range: the ratio is kept within [1 - range, 1 + range]. Called
  // again (a parameter changed) it keeps the estimate.
  void configure(float tau_s, float range, const core::Airframe& airframe, float thr_mdl_fac, float motor_tau_s);
  // Back to ratio 1, not valid (disarmed).
  void reset();
  // One accelerometer sample (body FRD specific force, m/s^2) with the motor commands in force while it
  // was taken (normalized, NaN = off), dt s since the last sample. Not flying (`airborne` false, motors off
  // or below 30% of hover thrust) or not near hover (specific force along z more than kHoverBand off 1 g):
  // the estimate holds.
  void update(const float accel_frd[3], const float* control, int num_controls, float dt, bool airborne);

  static constexpr float kHoverBand = 0.3f;
  bool enabled() const { return tau_ > 0.f; }
  float ratio() const { return ratio_; }
  // The thrust along -z body the motors deliver now by the model (lagged commands x ratio), N; 0 with a
  // motor off. Kept also while the estimator is off (ratio 1): the external force estimate needs it.
  float thrust_now() const { return modelled_now_n_ * ratio_; }
  bool valid() const { return airborne_s_ >= 3.f * tau_ && tau_ > 0.f; }  // 95% of the way from 1
  // Normalized collective command that holds the vehicle at this ratio (the motors' mean curve).
  float hover_command() const;

 private:
  core::Airframe airframe_{};
  float tau_ = 0.f, range_ = 0.f, thr_mdl_fac_ = 0.f, motor_tau_ = 0.f;
  float motor_n_[core::Airframe::kMaxMotors] = {};  // each motor's modelled thrust, lagged
  bool motors_started_ = false;
  float weight_n_ = 0.f;     // airframe mass x g
  float delivered_n_ = 0.f;  // low-passed mass x specific force along -z
  float modelled_n_ = 0.f;   // low-passed modelled thrust along -z
  float airborne_s_ = 0.f;
  float ratio_ = 1.f;
  float modelled_now_n_ = 0.f;  // the last sample's modelled thrust along -z, unfiltered
};

}  // namespace nnfc::estimator
