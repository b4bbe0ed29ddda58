// The neural module's control half: run() and step(), on every gyro sample. Start, policy loading and
// parameters are in neural_control_setup.cpp.
#include "modules/neural_control/neural_control.h"

#include <math.h>
#include <string.h>

#include "core/math.h"
#include "modules/neural_control/action_mapping.h"

namespace nnfc::neural_control {

void NeuralControl::run() {
  const uint64_t t_start = timing_->now_us();
  msg::vehicle_angular_velocity_s angvel;
  angvel_sub_.copy(angvel);
  msg::vehicle_control_mode_s mode{};
  mode_sub_.copy(mode);
  const bool active = mode_id_ >= 0 && mode.flag_armed && mode.nav_state == mode_id_ && mode.timestamp != 0;
  if (!active) {
    active_ = false;
    return;
  }
  const uint64_t now = ctx_.clock.now_us();
  if (!active_ || mode_left_) {
    // Entering: the fault from an earlier visit is cleared, the floor is measured from the takeoff point.
    active_ = true;
    mode_left_ = false;
    fault_ = Fault::kNone;
    const auto& home = ctx_.topics.home_position;
    home_z_ = home.published() ? home.latest().z : NAN;
    entered_at_ = now;
    last_step_at_ = now;
    if (ctx_.params.generation() != param_generation_) update_params();
    envelope_.reset(home_z_);
    msg::vehicle_local_position_s lpos{};
    lpos_sub_.copy(lpos);
    hold_[0] = lpos.x, hold_[1] = lpos.y, hold_[2] = lpos.z;
    msg::vehicle_attitude_s att{};
    att_sub_.copy(att);
    hold_yaw_ = att.timestamp ? ned_heading(att.q) : 0.f;
    publish_status();  // no fault any more
  }
  if (fault_ != Fault::kNone) return;  // latched: the commander is taking over
  if (ctx_.params.generation() != param_generation_) update_params();

  fault_ = step(now, angvel);
  report_.timestamp = now;
  report_.controller_time = static_cast<int32_t>(timing_->now_us() - t_start);
  ctx_.topics.neural_control.publish(report_);
  if (fault_ != Fault::kNone) publish_status();  // the commander fails over at its next run
}

Fault NeuralControl::step(uint64_t now, const msg::vehicle_angular_velocity_s& angvel) {
  report_.inference_time = 0;
  if (!model_ok_) return Fault::kNoModel;
  msg::vehicle_local_position_s lpos;
  msg::vehicle_attitude_s att;
  msg::trajectory_setpoint_s traj;
  lpos_sub_.copy(lpos);
  att_sub_.copy(att);
  traj_sub_.copy(traj);
  if (!lpos.timestamp || now - lpos.timestamp > msg::vehicle_local_position_s::kStaleAfterUs || !lpos.xy_valid ||
      !lpos.z_valid || !lpos.v_xy_valid || !lpos.v_z_valid)
    return Fault::kStalePosition;
  if (!att.timestamp || now - att.timestamp > msg::vehicle_attitude_s::kStaleAfterUs) return Fault::kStaleAttitude;
  if (!angvel.timestamp || now - angvel.timestamp > msg::vehicle_angular_velocity_s::kStaleAfterUs)
    return Fault::kStaleAngularVelocity;

  // The mission's setpoint if one came since entry and is recent (per axis: finite components); else the
  // hold point: where the mode was entered, or the last setpoint once setpoints stop coming.
  const bool sp_ok = traj.timestamp >= entered_at_ && now - traj.timestamp <= kSetpointTimeoutUs;
  float sp[3];
  for (int i = 0; i < 3; ++i) {
    if (sp_ok && isfinite(traj.position[i])) hold_[i] = traj.position[i];
    sp[i] = hold_[i];
  }
  const float dt = static_cast<float>(now - last_step_at_) * 1e-6f;
  last_step_at_ = now;
  if (sp_ok && isfinite(traj.yaw)) {
    // The held heading moves toward the setpoint's at most NN_YAW_SLEW (observation.h).
    hold_yaw_ = slew_heading(hold_yaw_, traj.yaw, yaw_slew_, dt);
  }

  const float pos[3] = {lpos.x, lpos.y, lpos.z};
  const float vel[3] = {lpos.vx, lpos.vy, lpos.vz};
  // Leaning into a push (NN_EXTF_K, by default the policy's metadata extf_k): the policy sees the horizontal setpoint
  // moved by -F / (m k), so that its position loop, of stiffness k, answers the estimated external force F as it
  // happens instead of after F has moved the vehicle. The envelope judges the flight against that setpoint too.
  // Tilting into it (NN_EXTF_TILT): the policy sees the attitude relative to the tilt that holds F, and the
  // rates relative to that tilt's turn. The envelope predicts with F too.
  float q[4] = {att.q[0], att.q[1], att.q[2], att.q[3]};
  float w[3] = {angvel.xyz[0], angvel.xyz[1], angvel.xyz[2]};
  envelope_.set_external_force(apply_external_force(
      ctx_.topics.external_force_estimate.latest(), now, ctx_.airframe.mass, extf_k_ < 0.f ? policy_.extf_k : extf_k_,
      extf_tilt_ < 0.f ? policy_.extf_tilt : extf_tilt_, dt, tilt_rate_, sp, q, w));
  float* obs = report_.observation;
  build_observation(q, pos, vel, w, sp, obs);
  // Any policy holds ENU yaw 0; seen in the setpoint's heading frame it holds the setpoint's heading.
  rotate_observation_heading(obs, enu_yaw_of_ned_heading(hold_yaw_));
  for (int i = 0; i < kObservationSize; ++i)
    if (!isfinite(obs[i])) return Fault::kNonFiniteInput;
  // The envelope (envelope.h): tilt, rates, speed now; the command's consequences after inference.
  if (const Fault f = envelope_.check_state(att.q, vel, angvel.xyz, dt); f != Fault::kNone) return f;

  float* in = interp_.input_f32(0);
  memcpy(in, obs, sizeof(float) * kObservationSize);
  const uint64_t t0 = timing_->now_us();
  interp_.invoke();
  const uint64_t t1 = timing_->now_us();
  report_.inference_time = static_cast<int32_t>(t1 - t0);
  const float* out = interp_.output_f32(0);
  bool finite = true;
  for (int i = 0; i < kActionSize; ++i) {
    report_.network_output[i] = out[i];
    finite = finite && isfinite(out[i]);
  }
  if (!finite) return Fault::kNonFiniteOutput;
  const uint64_t judged_us = modeled_inference_us_ ? modeled_inference_us_ : t1 - t0;
  if (judged_us > inference_budget_us_) return Fault::kInferenceOverBudget;

  float thrust[kActionSize];
  for (int i = 0; i < kActionSize; ++i) thrust[i] = action_to_thrust(out[i], policy_.thrust);
  if (const Fault f = envelope_.check_command(pos, vel, sp, thrust, dt); f != Fault::kNone) return f;

  msg::actuator_motors_s m;
  m.timestamp = now;
  m.timestamp_sample = angvel.timestamp_sample;
  m.reversible_flags = 0;
  // The policy's newtons are the model vehicle's: on one that delivers another thrust per command (heavier,
  // weaker motors, a sagging battery) the hover thrust estimate scales them back to it.
  const float scale = thrust_scale_of_ratio(ctx_.topics.hover_thrust_estimate.latest().thrust_ratio);
  for (int i = 0; i < kActionSize; ++i)
    m.control[i] = core::thrust_to_command(thrust[i] * scale, ctx_.airframe.motors[i].max_thrust, thr_mdl_fac_);
  for (int i = kActionSize; i < msg::actuator_motors_s::kMaxMotors; ++i) m.control[i] = NAN;
  ctx_.topics.actuator_motors.publish(m);
  ++steps_;
  return Fault::kNone;
}

}  // namespace nnfc::neural_control
