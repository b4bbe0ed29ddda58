#include "modules/commander/builtin_modes.h"

#include <math.h>

#include "core/math.h"

namespace nnfc::commander {

namespace {
void fill_nan(msg::trajectory_setpoint_s& s) {
  for (int i = 0; i < 3; ++i) s.position[i] = s.velocity[i] = s.acceleration[i] = s.jerk[i] = NAN;
  s.yaw = s.yawspeed = NAN;
}
}  // namespace

void PositionMode::on_enter(const ModeInputs& in) {
  const auto& lp = *in.local_position;
  hold_[0] = lp.x, hold_[1] = lp.y, hold_[2] = lp.z;
  yaw_ = lp.heading;
  if (in.setpoint_recent && in.setpoint) {
    const auto& sp = *in.setpoint;
    for (int i = 0; i < 3; ++i)
      if (isfinite(sp.position[i])) hold_[i] = sp.position[i];
    if (isfinite(sp.yaw)) yaw_ = sp.yaw;
  }
}

void PositionMode::update(const ModeInputs&, ModeOutput& out) {
  fill_nan(out.setpoint);
  for (int i = 0; i < 3; ++i) out.setpoint.position[i] = hold_[i];
  out.setpoint.yaw = yaw_;
  out.publish_setpoint = true;
}

void TakeoffMode::on_enter(const ModeInputs& in) {
  const auto& lp = *in.local_position;
  xy_[0] = in.home[0], xy_[1] = in.home[1];
  z_start_ = lp.z;
  z_target_ = in.home[2] - in.takeoff_altitude;
  yaw_ = lp.heading;
}

void TakeoffMode::update(const ModeInputs& in, ModeOutput& out) {
  const float speed = settings_.takeoff_speed;
  const float t = (in.now - in.entered_at) * 1e-6f;
  // Setpoint ramps from the start height to the target (NED: up is -z).
  float dir = z_target_ < z_start_ ? -1.f : 1.f;
  float z = z_start_ + dir * speed * t;
  bool ramp_done = dir < 0 ? z <= z_target_ : z >= z_target_;
  if (ramp_done) z = z_target_;
  fill_nan(out.setpoint);
  out.setpoint.position[0] = xy_[0];
  out.setpoint.position[1] = xy_[1];
  out.setpoint.position[2] = z;
  out.setpoint.velocity[0] = out.setpoint.velocity[1] = 0.f;
  out.setpoint.velocity[2] = ramp_done ? 0.f : dir * speed;
  out.setpoint.yaw = yaw_;
  out.publish_setpoint = true;
  const auto& lp = *in.local_position;
  if (ramp_done && fabsf(lp.z - z_target_) < 0.1f && fabsf(lp.vz) < 0.3f) out.next_mode = "position";
}

void LandMode::on_enter(const ModeInputs& in) {
  xy_[0] = in.local_position->x, xy_[1] = in.local_position->y;
  yaw_ = in.local_position->heading;
  if (in.setpoint_recent && in.setpoint) {
    if (isfinite(in.setpoint->position[0]) && isfinite(in.setpoint->position[1]))
      xy_[0] = in.setpoint->position[0], xy_[1] = in.setpoint->position[1];
    if (isfinite(in.setpoint->yaw)) yaw_ = in.setpoint->yaw;
  }
}

void LandMode::update(const ModeInputs&, ModeOutput& out) {
  fill_nan(out.setpoint);
  out.setpoint.position[0] = xy_[0];
  out.setpoint.position[1] = xy_[1];
  out.setpoint.velocity[2] = settings_.land_speed;
  out.setpoint.yaw = yaw_;
  out.publish_setpoint = true;
}

void OffboardMode::update(const ModeInputs& in, ModeOutput& out) {
  const float loss_t = settings_.offboard_loss_t;
  const uint64_t last = in.setpoint ? in.setpoint->timestamp : 0;
  const uint64_t since = last > in.entered_at ? last : in.entered_at;  // wait loss_t for the first one
  if (in.now > since && (in.now - since) * 1e-6f > loss_t) out.failsafe_reason = "offboard setpoints lost";
}

void DescendMode::on_enter(const ModeInputs& in) {
  yaw_ = core::Quat::from(in.attitude->q).yaw();
  integral_ = 0;
  last_ = in.now;
  open_loop_since_ = 0;
}

void DescendMode::update(const ModeInputs& in, ModeOutput& out) {
  const float dt = in.now > last_ ? core::clamp((in.now - last_) * 1e-6f, 0.f, 0.02f) : 0.f;
  last_ = in.now;
  float thrust = 0;  // on the ground: idle (the land detector disarms)
  if (!in.landed) {
    if (in.vertical_velocity_fresh) {
      const float error = settings_.land_speed - in.local_position->vz;  // NED: positive = descend faster
      integral_ = core::clamp(integral_ + error * dt, -2.f, 4.f);
      const float accel_down = kVelocityGain * error + kIntegralGain * integral_;
      thrust = in.hover_thrust * core::clamp(1.f - accel_down / core::kGravity, 0.2f, 1.5f);
    } else {  // no vertical velocity left: open loop, easing off so the land detector ends it on the ground
      if (!open_loop_since_) open_loop_since_ = in.now;
      const float t = (in.now - open_loop_since_) * 1e-6f;
      thrust = in.hover_thrust * fmaxf(kOpenLoopThrust - kOpenLoopEase * t, 0.5f);
    }
  }
  msg::vehicle_attitude_setpoint_s& a = out.attitude_setpoint;
  core::Quat::from_euler(0.f, 0.f, yaw_).to(a.q_d);
  a.thrust_body[0] = a.thrust_body[1] = 0.f;
  a.thrust_body[2] = -thrust;
  a.yaw_sp_move_rate = 0.f;
  out.publish_attitude_setpoint = true;
}

}  // namespace nnfc::commander
