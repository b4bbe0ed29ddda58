#include "modules/mc_control/position_control.h"

#include <math.h>

namespace nnfc::mc_control {

using core::Vec3;

core::Quat attitude_from_thrust_and_yaw(const Vec3& thrust_dir, float yaw) {
  Vec3 body_z = -thrust_dir.normalized();
  Vec3 x_c{cosf(yaw), sinf(yaw), 0.f};
  Vec3 body_y = body_z.cross(x_c);
  if (body_y.norm_squared() < 1e-8f) body_y = Vec3{0, 1, 0};  // thrust horizontal: any yaw
  body_y = body_y.normalized();
  if (body_z.z < 0) body_y = -body_y;  // upside down: keep the heading
  Vec3 body_x = body_y.cross(body_z);
  core::Mat3 r;
  for (int i = 0; i < 3; ++i) {
    r.m[i][0] = body_x[i];
    r.m[i][1] = body_y[i];
    r.m[i][2] = body_z[i];
  }
  return core::Quat::from_dcm(r);
}

AttitudeSetpoint PositionControl::update(const PositionState& s, const PositionSetpoint& sp, float heading, float dt) {
  AttitudeSetpoint out;
  // Position P -> velocity setpoint (feed-forward added), per axis where the position is controlled.
  Vec3 vel_sp;
  bool vel_ctrl[3];
  const float pos_gain[3] = {g_.xy_p, g_.xy_p, g_.z_p};
  for (int i = 0; i < 3; ++i) {
    bool has_pos = isfinite(sp.position[i]);
    bool has_vel = isfinite(sp.velocity[i]);
    float v = has_vel ? sp.velocity[i] : 0.f;
    if (has_pos) v += pos_gain[i] * (sp.position[i] - s.position[i]);
    vel_sp[i] = v;
    vel_ctrl[i] = has_pos || has_vel;
  }
  // Velocity limits: horizontal norm, climb and descent separately.
  float vxy = sqrtf(vel_sp.x * vel_sp.x + vel_sp.y * vel_sp.y);
  if (vxy > g_.vel_xy_max && vxy > 0) {
    vel_sp.x *= g_.vel_xy_max / vxy;
    vel_sp.y *= g_.vel_xy_max / vxy;
  }
  vel_sp.z = core::clamp(vel_sp.z, -g_.vel_up_max, g_.vel_down_max);

  // Velocity PID -> acceleration (D on the measured acceleration, so setpoint steps do not kick).
  Vec3 vel_err = vel_sp - s.velocity;
  const float kp[3] = {g_.vel_xy_p, g_.vel_xy_p, g_.vel_z_p};
  const float kd[3] = {g_.vel_xy_d, g_.vel_xy_d, g_.vel_z_d};
  Vec3 acc_sp;
  for (int i = 0; i < 3; ++i) {
    if (!vel_ctrl[i]) vel_err[i] = 0.f;
    float ff = isfinite(sp.acceleration[i]) ? sp.acceleration[i] : 0.f;
    acc_sp[i] = kp[i] * vel_err[i] + vel_int_[i] - kd[i] * s.acceleration[i] + ff;
  }

  // Specific force wanted: f = a - g (NED, g along +z). Thrust pushes along f.
  const float g = core::kGravity;
  Vec3 f = acc_sp - Vec3{0, 0, g};
  // Never ask for downward thrust; keep a minimum vertical component.
  float up = -f.z;
  const float up_min = 0.1f * g;
  if (up < up_min) up = up_min;
  // Tilt limit: |f_xy| <= tan(tilt_max) * up.
  float fxy = sqrtf(f.x * f.x + f.y * f.y);
  float fxy_max = tanf(g_.tilt_max) * up;
  Vec3 fh{f.x, f.y, 0};
  if (fxy > fxy_max && fxy > 0) fh *= fxy_max / fxy;
  // Thrust limits (newtons): vertical first, but a horizontal demand keeps up to MPC_THR_XY_MARG of
  // the maximum for itself; horizontal gets what is left of the maximum.
  const float t_max = g_.thr_max * max_thrust_, t_min = g_.thr_min * max_thrust_;
  Vec3 thr_h = fh * mass_;
  float thr_h_n = thr_h.norm();
  float reserved = fminf(thr_h_n, g_.thr_xy_margin * t_max);
  float t_up_lim = core::clamp(mass_ * up, t_min, sqrtf(fmaxf(t_max * t_max - reserved * reserved, 0.f)));
  float t_xy_room = sqrtf(fmaxf(t_max * t_max - t_up_lim * t_up_lim, 0.f));
  if (thr_h_n > t_xy_room && thr_h_n > 0) thr_h *= t_xy_room / thr_h_n;
  Vec3 thrust_vec{thr_h.x, thr_h.y, -t_up_lim};  // N, world NED
  float thrust_n = thrust_vec.norm();
  if (thrust_n < t_min) thrust_n = t_min;

  // Acceleration actually produced (for anti-windup by back-calculation).
  Vec3 acc_lim = thrust_vec / mass_ + Vec3{0, 0, g};
  const float ki[3] = {g_.vel_xy_i, g_.vel_xy_i, g_.vel_z_i};
  for (int i = 0; i < 3; ++i) {
    if (!vel_ctrl[i]) continue;
    // Error that the limited output corresponds to: integrate that, not the raw error.
    float err_aw = vel_err[i] - (kp[i] > 0 ? (acc_sp[i] - acc_lim[i]) / kp[i] : 0.f);
    vel_int_[i] += ki[i] * err_aw * dt;
    // Integral no larger than the gravity-scale authority it may need.
    vel_int_[i] = core::clamp(vel_int_[i], -g, g);
  }

  float yaw = isfinite(sp.yaw) ? sp.yaw : heading;
  out.q_d = attitude_from_thrust_and_yaw(thrust_vec / thrust_n, yaw);
  // Collective along body z: the vehicle's own tilt is handled by the attitude loop; use the full norm.
  out.thrust = thrust_n;
  out.thrust_normalized = max_thrust_ > 0 ? thrust_n / max_thrust_ : 0.f;
  out.yaw_rate_ff = isfinite(sp.yawspeed) ? sp.yawspeed : 0.f;
  out.velocity_sp = vel_sp;
  out.acceleration_sp = acc_sp;
  return out;
}

}  // namespace nnfc::mc_control
