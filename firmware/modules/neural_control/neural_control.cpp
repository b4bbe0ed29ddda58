#include "modules/neural_control/neural_control.h"

#include <math.h>
#include <string.h>

#include "core/math.h"
#include "core/text_builder.h"
#include "modules/neural_control/action_mapping.h"
#include "modules/neural_control/inference_cost.h"
#include "modules/neural_control/neural_control_params.h"

namespace nnfc::neural_control {

namespace {
void set_error(nn::Error* e, nn::Status s, const char* text) {
  if (!e) return;
  e->status = s;
  core::TextBuilder(e->message, sizeof e->message).put(text);
}
}  // namespace

bool NeuralControl::init() {
  if (ctx_.params.add(kParams) != core::ParamResult::Ok) return false;
  auto& t = ctx_.topics;
  angvel_sub_.subscribe(t.vehicle_angular_velocity);
  att_sub_.subscribe(t.vehicle_attitude);
  lpos_sub_.subscribe(t.vehicle_local_position);
  traj_sub_.subscribe(t.trajectory_setpoint);
  mode_sub_.subscribe(t.vehicle_control_mode);
  update_params();
  return t.vehicle_control_mode.register_callback(mode_watch_) && trigger_on(t.vehicle_angular_velocity);
}

void NeuralControl::ModeWatch::on_publish() {
  const msg::vehicle_control_mode_s& m = owner->ctx_.topics.vehicle_control_mode.latest();
  if (!(m.flag_armed && m.nav_state == owner->mode_id_)) owner->mode_left_ = true;
}

void NeuralControl::publish_status() {
  if (mode_id_ < 0) return;  // no mode to report on yet
  msg::mode_status_s s{};
  s.timestamp = ctx_.clock.now_us();
  s.nav_state = static_cast<uint8_t>(mode_id_);
  const char* why = entry_check();
  s.ready = why == nullptr;
  s.fault = fault_ != Fault::kNone;
  s.min_height = envelope_.min_height();
  const char* reason = s.fault ? fault_reason(fault_) : why ? why : "";
  core::TextBuilder(s.reason, sizeof s.reason).put(reason);
  ctx_.topics.mode_status.publish(s);
}

const nn::ModelBase& NeuralControl::no_model() {
  static constexpr nn::ModelBase kNone{nn::detail::ModelState{}};
  return kNone;
}

bool NeuralControl::load_model(const void* data, size_t size, nn::Error* error) {
  model_ok_ = false;
  model_ = &no_model();
  nn::Error local;
  nn::Error* err = error ? error : &local;
  nn::ModelBase* slot = slots_[0].get();
  if (!slot) {
    set_error(err, nn::Status::kTooLarge,
              "this build opens no policy at run time (NNFC_NEURAL_MAX_TENSORS is 0): its policy is prepared at "
              "build time");
    return false;
  }
  if (slot->open(data, size, err) != nn::Status::kOk) {
    publish_status();
    return false;
  }
  return use_model(*slot, err);
}

bool NeuralControl::fits(const nn::ModelBase& model, PolicyInfo* info, nn::Error* err) const {
  char detail[sizeof err->message];
  if (check_policy_model(model, info, detail, sizeof detail)) {
    set_error(err, nn::Status::kBadTensor, detail);
    return false;
  }
  if (model.arena_bytes() > kArenaBytes) {
    set_error(err, nn::Status::kArenaTooSmall, "model needs a larger arena than NNFC_NEURAL_ARENA_BYTES");
    return false;
  }
  return true;
}

bool NeuralControl::use_model(const nn::ModelBase& model, nn::Error* error) {
  model_ok_ = false;
  model_ = &no_model();
  nn::Error local;
  nn::Error* err = error ? error : &local;
  if (fits(model, &policy_, err) && interp_.init(model, arena_, sizeof arena_, err) == nn::Status::kOk) {
    model_ = &model;
    model_ok_ = true;
    if (model_time_) modeled_inference_us_ = neural_control::modeled_inference_us(model);
  }
  publish_status();  // ready or not: the commander's entry check follows
  return model_ok_;
}

void NeuralControl::model_inference_time() {
  model_time_ = true;
  if (model_ok_) modeled_inference_us_ = neural_control::modeled_inference_us(*model_);
}

bool NeuralControl::switch_model(const void* data, size_t size, nn::Error* error) {
  nn::Error local;
  nn::Error* err = error ? error : &local;
  nn::ModelBase* spare = slots_[0].get() == model_ ? slots_[1].get() : slots_[0].get();
  if (!spare) {
    set_error(err, nn::Status::kTooLarge, "this build opens no policy at run time (NNFC_NEURAL_MAX_TENSORS is 0)");
    return false;
  }
  if (active_) {
    set_error(err, nn::Status::kBadArgument, "the neural mode is flying: switch policies outside it");
    return false;
  }
  PolicyInfo info;
  if (spare->open(data, size, err) != nn::Status::kOk || !fits(*spare, &info, err)) return false;
  return use_model(*spare, err);  // binds it (the same checks pass again)
}

const char* NeuralControl::entry_check() const {
  if (!model_ok_) return "no verified policy model loaded";
  if (ctx_.airframe.num_motors != kActionSize) return "the policy drives 4 motors; the airframe has another count";
  for (int i = 0; i < kActionSize; ++i)
    if (!(ctx_.airframe.motors[i].max_thrust > 0)) return "airframe motor max_thrust must be > 0";
  return nullptr;
}

void NeuralControl::update_params() {
  const core::Params& p = ctx_.params;
  param_generation_ = p.generation();
  auto v = [&](const char* name) { return p.get(p.find(name)); };
  envelope_.configure(p, ctx_.airframe);
  inference_budget_us_ = static_cast<uint32_t>(v("NN_INF_BUDGET_US"));
  thr_mdl_fac_ = v("THR_MDL_FAC");
  yaw_slew_ = v("NN_YAW_SLEW") * (core::kPi / 180.f);
  publish_status();  // NN_MIN_HGT may have changed
}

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
  float* obs = report_.observation;
  build_observation(att.q, pos, vel, angvel.xyz, sp, obs);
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
