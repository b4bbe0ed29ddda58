#include "modules/mc_control/mc_control.h"

#include <math.h>

#include "modules/mc_control/mc_control_params.h"

namespace nnfc::mc_control {

using core::Quat;
using core::Vec3;

namespace {
constexpr float kDeg = core::kPi / 180.f;
float nan() { return NAN; }
}  // namespace

bool McControl::init() {
  if (ctx_.params.add(kParams) != core::ParamResult::Ok) return false;
  p_base_ = ctx_.params.find(kParams[0].name);
  if (!allocation_.configure(ctx_.airframe)) return false;
  mass_ = ctx_.airframe.mass > 0 ? ctx_.airframe.mass : 1.f;
  inertia_ = Vec3{ctx_.airframe.inertia[0], ctx_.airframe.inertia[1], ctx_.airframe.inertia[2]};
  position_.set_vehicle(mass_, allocation_.max_total_thrust());
  auto& t = ctx_.topics;
  angvel_sub_.subscribe(t.vehicle_angular_velocity);
  att_sub_.subscribe(t.vehicle_attitude);
  lpos_sub_.subscribe(t.vehicle_local_position);
  traj_sub_.subscribe(t.trajectory_setpoint);
  mode_sub_.subscribe(t.vehicle_control_mode);
  status_sub_.subscribe(t.vehicle_status);
  att_sp_sub_.subscribe(t.vehicle_attitude_setpoint);
  rates_sp_sub_.subscribe(t.vehicle_rates_setpoint);
  update_params();
  return trigger_on(t.vehicle_angular_velocity);
}

void McControl::update_params() {
  const core::Params& p = ctx_.params;
  param_generation_ = p.generation();
  auto v = [&](const char* name) { return p.get(p.find(name)); };
  PositionGains pg;
  pg.xy_p = v("MPC_XY_P");
  pg.z_p = v("MPC_Z_P");
  pg.vel_xy_max = v("MPC_XY_VEL_MAX");
  pg.vel_up_max = v("MPC_Z_VEL_MAX_UP");
  pg.vel_down_max = v("MPC_Z_VEL_MAX_DN");
  pg.vel_xy_p = v("MPC_XY_VEL_P_ACC");
  pg.vel_xy_i = v("MPC_XY_VEL_I_ACC");
  pg.vel_xy_d = v("MPC_XY_VEL_D_ACC");
  pg.vel_z_p = v("MPC_Z_VEL_P_ACC");
  pg.vel_z_i = v("MPC_Z_VEL_I_ACC");
  pg.vel_z_d = v("MPC_Z_VEL_D_ACC");
  pg.tilt_max = v("MPC_TILTMAX_AIR") * kDeg;
  pg.thr_min = v("MPC_THR_MIN");
  pg.thr_max = v("MPC_THR_MAX");
  pg.thr_xy_margin = v("MPC_THR_XY_MARG");
  position_.set_gains(pg);
  AttitudeGains ag;
  ag.p = Vec3{v("MC_ROLL_P"), v("MC_PITCH_P"), v("MC_YAW_P")};
  ag.yaw_weight = v("MC_YAW_WEIGHT");
  ag.rate_max = Vec3{v("MC_ROLLRATE_MAX"), v("MC_PITCHRATE_MAX"), v("MC_YAWRATE_MAX")} * kDeg;
  attitude_.set_gains(ag);
  RateGains rg;
  rg.p = Vec3{v("MC_ROLLRATE_P"), v("MC_PITCHRATE_P"), v("MC_YAWRATE_P")};
  rg.i = Vec3{v("MC_ROLLRATE_I"), v("MC_PITCHRATE_I"), v("MC_YAWRATE_I")};
  rg.d = Vec3{v("MC_ROLLRATE_D"), v("MC_PITCHRATE_D"), v("MC_YAWRATE_D")};
  rg.integrator_limit = Vec3{v("MC_RR_INT_LIM"), v("MC_PR_INT_LIM"), v("MC_YR_INT_LIM")};
  rate_.set_gains(rg);
  thr_mdl_fac_ = v("THR_MDL_FAC");
}

void McControl::reset_controllers() {
  position_.reset();
  rate_.reset();
  have_att_sp_ = false;
  holding_ = false;
  for (int& s : saturation_) s = 0;
}

void McControl::publish_motors_off(uint64_t now, uint64_t sample) {
  msg::actuator_motors_s m{};
  m.timestamp = now;
  m.timestamp_sample = sample;
  for (float& c : m.control) c = nan();
  ctx_.topics.actuator_motors.publish(m);
}

void McControl::run() {
  if (ctx_.params.generation() != param_generation_) update_params();
  const uint64_t now = ctx_.clock.now_us();
  msg::vehicle_angular_velocity_s angvel;
  angvel_sub_.copy(angvel);
  msg::vehicle_control_mode_s mode{};
  mode_sub_.copy(mode);
  msg::vehicle_status_s status{};
  status_sub_.copy(status);

  const bool active = mode.flag_armed && mode.flag_control_rates_enabled;
  if (!active) {
    reset_controllers();
    was_active_ = false;
    last_rate_sample_ = angvel.timestamp_sample;
    // Disarmed: the motors are off (NaN), whichever module commanded them in flight (after a disarm in a
    // mode whose motors another module owned, nothing else would replace its last command).
    if (!mode.flag_armed) publish_motors_off(now, angvel.timestamp_sample);
    return;
  }
  if (!was_active_) {
    reset_controllers();
    was_active_ = true;
  }
  if (status.landed) {  // on the ground: no integration against the ground
    position_.reset();
    rate_.reset();
  }

  msg::vehicle_attitude_s att{};
  att_sub_.copy(att);
  const Quat q = Quat::from(att.q).normalized();

  // Position and velocity loops on each new local position.
  msg::vehicle_local_position_s lpos{};
  if (mode.flag_control_velocity_enabled && lpos_sub_.update(lpos)) {
    float dt = last_lpos_sample_ ? (lpos.timestamp_sample - last_lpos_sample_) * 1e-6f : 0.01f;
    dt = core::clamp(dt, 0.001f, 0.05f);
    last_lpos_sample_ = lpos.timestamp_sample;
    msg::trajectory_setpoint_s traj{};
    traj_sub_.copy(traj);
    PositionSetpoint sp;
    bool have_sp = traj.timestamp != 0;
    if (!have_sp) {  // nothing commanded yet: hold where we are
      if (!holding_) {
        hold_[0] = lpos.x, hold_[1] = lpos.y, hold_[2] = lpos.z;
        hold_yaw_ = lpos.heading;
        holding_ = true;
      }
    }
    for (int i = 0; i < 3; ++i) {
      sp.position[i] = have_sp ? traj.position[i] : hold_[i];
      sp.velocity[i] = have_sp ? traj.velocity[i] : nan();
      sp.acceleration[i] = have_sp ? traj.acceleration[i] : nan();
      if (!mode.flag_control_position_enabled) sp.position[i] = nan();
    }
    sp.yaw = have_sp ? traj.yaw : hold_yaw_;
    sp.yawspeed = have_sp ? traj.yawspeed : nan();
    PositionState s{Vec3{lpos.x, lpos.y, lpos.z}, Vec3{lpos.vx, lpos.vy, lpos.vz}, Vec3{lpos.ax, lpos.ay, lpos.az}};
    att_sp_ = position_.update(s, sp, lpos.heading, dt);
    have_att_sp_ = true;
    msg::vehicle_attitude_setpoint_s a{};
    a.timestamp = now;
    att_sp_.q_d.to(a.q_d);
    a.thrust_body[0] = a.thrust_body[1] = 0.f;
    a.thrust_body[2] = -att_sp_.thrust_normalized;
    a.yaw_sp_move_rate = att_sp_.yaw_rate_ff;
    ctx_.topics.vehicle_attitude_setpoint.publish(a);
  }

  if (!mode.flag_control_velocity_enabled && mode.flag_control_attitude_enabled) {
    msg::vehicle_attitude_setpoint_s a;
    if (att_sp_sub_.update(a)) {
      att_sp_.q_d = Quat::from(a.q_d).normalized();
      att_sp_.thrust_normalized = -a.thrust_body[2];
      att_sp_.thrust = att_sp_.thrust_normalized * allocation_.max_total_thrust();
      att_sp_.yaw_rate_ff = a.yaw_sp_move_rate;
      have_att_sp_ = true;
    }
  }
  // Attitude loop: its setpoint from the position loop, or else hold level with the thrust for hover.
  if (!have_att_sp_) {
    att_sp_.q_d = Quat::from_euler(0, 0, q.yaw());
    att_sp_.thrust = mass_ * core::kGravity;
    att_sp_.thrust_normalized = att_sp_.thrust / allocation_.max_total_thrust();
    att_sp_.yaw_rate_ff = 0;
    have_att_sp_ = true;
  }
  Vec3 rate_sp;
  if (mode.flag_control_attitude_enabled) {
    rate_sp = attitude_.update(q, att_sp_.q_d, att_sp_.yaw_rate_ff);
    msg::vehicle_rates_setpoint_s r{};
    r.timestamp = now;
    r.roll = rate_sp.x, r.pitch = rate_sp.y, r.yaw = rate_sp.z;
    r.thrust_body[2] = -att_sp_.thrust_normalized;
    ctx_.topics.vehicle_rates_setpoint.publish(r);
  } else {
    msg::vehicle_rates_setpoint_s r{};
    rates_sp_sub_.copy(r);
    rate_sp = Vec3{r.roll, r.pitch, r.yaw};
    att_sp_.thrust_normalized = -r.thrust_body[2];
    att_sp_.thrust = att_sp_.thrust_normalized * allocation_.max_total_thrust();
  }

  // Rate loop -> torque = I alpha + omega x I omega.
  float dt = last_rate_sample_ ? (angvel.timestamp_sample - last_rate_sample_) * 1e-6f : 0.f;
  last_rate_sample_ = angvel.timestamp_sample;
  dt = core::clamp(dt, 0.f, 0.02f);
  const Vec3 omega = Vec3::from(angvel.xyz);
  Vec3 alpha = rate_.update(omega, rate_sp, Vec3::from(angvel.xyz_derivative), dt, saturation_, !status.landed);
  Vec3 i_omega = inertia_.emult(omega);
  Vec3 torque = inertia_.emult(alpha) + omega.cross(i_omega);
  float thrust = att_sp_.thrust;

  msg::vehicle_torque_setpoint_s ts{};
  ts.timestamp = now;
  ts.timestamp_sample = angvel.timestamp_sample;
  torque.to(ts.xyz);
  ctx_.topics.vehicle_torque_setpoint.publish(ts);
  msg::vehicle_thrust_setpoint_s th{};
  th.timestamp = now;
  th.timestamp_sample = angvel.timestamp_sample;
  th.xyz[2] = -att_sp_.thrust_normalized;
  ctx_.topics.vehicle_thrust_setpoint.publish(th);

  if (!mode.flag_control_allocation_enabled) return;
  AllocationResult a = allocation_.allocate(torque, thrust, thr_mdl_fac_);
  for (int i = 0; i < 3; ++i) saturation_[i] = a.saturation[i];
  msg::actuator_motors_s m{};
  m.timestamp = now;
  m.timestamp_sample = angvel.timestamp_sample;
  for (int j = 0; j < msg::actuator_motors_s::kMaxMotors; ++j)
    m.control[j] = j < allocation_.motor_count() ? a.command[j] : nan();
  ctx_.topics.actuator_motors.publish(m);
}

}  // namespace nnfc::mc_control
