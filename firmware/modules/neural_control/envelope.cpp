#include "modules/neural_control/envelope.h"

#include <math.h>

#include "core/math.h"

namespace nnfc::neural_control {

void Envelope::configure(const core::Params& p, const core::Airframe& airframe) {
  auto v = [&](const char* name) { return p.get(p.find(name)); };
  constexpr float kDeg = core::kPi / 180.f;
  const float g = core::kGravity;
  cos_max_tilt_ = cosf(v("NN_MAX_TILT") * kDeg);
  att_react_t_ = v("NN_ATT_REACT_T");
  inv_2ang_brake_ = 0.5f / (v("NN_ANG_BRAKE") * kDeg);
  inv_level_rate_ = 1.f / (v("NN_LEVEL_RATE") * kDeg);
  const float rate = v("NN_MAX_RATE") * kDeg;
  max_rate_sq_ = rate * rate;
  max_yaw_rate_ = v("NN_MAX_YAW_RATE") * kDeg;
  const float speed = v("NN_MAX_SPEED");
  max_speed_sq_ = speed * speed;
  const float err = v("NN_MAX_POS_ERR");
  max_stop_err_sq_ = err * err;
  min_height_ = v("NN_MIN_HGT");
  react_t_ = v("NN_REACT_T");

  // Airframe: hover thrust and the largest total thrust (the policy's motors push along -body z, as the
  // policy interface has it).
  const float mass = airframe.mass > 0 ? airframe.mass : 1.f;
  inv_mass_ = 1.f / mass;
  hover_n_ = mass * g;
  float t_max = 0;
  for (int i = 0; i < airframe.num_motors; ++i) t_max += airframe.motors[i].max_thrust;
  for (int i = 0; i < 4; ++i) {
    arm_x_[i] = i < airframe.num_motors ? airframe.motors[i].position[0] : 0.f;
    arm_y_[i] = i < airframe.num_motors ? airframe.motors[i].position[1] : 0.f;
  }
  inv_ixx_ = airframe.inertia[0] > 0 ? 1.f / airframe.inertia[0] : 0.f;
  inv_iyy_ = airframe.inertia[1] > 0 ? 1.f / airframe.inertia[1] : 0.f;
  // Braking the cascade is counted on: NN_BRAKE_ACC, but never more than half of what the airframe can
  // do. Stopping a descent takes thrust above weight (T_max / m - g); stopping a climb only gravity,
  // since the cascade keeps a minimum collective thrust (MPC_THR_MIN).
  const float brake = v("NN_BRAKE_ACC");
  const float up_phys = 0.5f * (t_max * inv_mass_ - g);
  const float brake_up = fmaxf(fminf(brake, up_phys), 0.1f);  // an airframe that cannot hover: 0.1 m/s^2
  const float brake_down = fminf(brake, 0.5f * g);
  inv_2brake_xy_ = 0.5f / brake;
  inv_2brake_up_ = 0.5f / brake_up;
  inv_2brake_down_ = 0.5f / brake_down;

  thr_lo_n_ = v("NN_THR_MIN") * hover_n_;
  thr_hi_n_ = v("NN_THR_MAX") * hover_n_;
  thr_time_ = v("NN_THR_TIME");
}

void Envelope::reset(float home_z) {
  has_home_ = isfinite(home_z);
  home_z_ = has_home_ ? home_z : 0.f;
  thrust_f_ = hover_n_;
  outside_time_ = 0;
  rates_f_[0] = rates_f_[1] = rates_f_[2] = 0;
  torque_f_[0] = torque_f_[1] = 0;
  fig_ = EnvelopeFigures{};
}

Fault Envelope::check_state(const float q[4], const float vel[3], const float rates[3], float dt) {
  fig_.cos_tilt = 1.f - 2.f * (q[1] * q[1] + q[2] * q[2]);  // R22: body z against world z
  // Forward-Euler step of the low-pass (dt is a control step, far below the time constant; capped at 1).
  const float beta = fminf(dt * (1.f / kRateFilterTau), 1.f);
  for (int i = 0; i < 3; ++i) rates_f_[i] += beta * (rates[i] - rates_f_[i]);
  const float rp_sq = rates_f_[0] * rates_f_[0] + rates_f_[1] * rates_f_[1];
  const float speed_sq = vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2];
  fig_.rate_rp_sq = rp_sq;
  fig_.rate_yaw = fabsf(rates_f_[2]);
  fig_.speed_sq = speed_sq;

  // Predicted tilt. With R = R(q) (body -> world), cos(tilt) = R22 and d/dt R22 = R20 w_y - R21 w_x, so
  // the tilt grows at (R21 w_x - R20 w_y) / sin(tilt); near level, where that is undefined, at |(w_x, w_y)|.
  const float w = q[0], x = q[1], y = q[2], z = q[3];
  const float r20 = 2.f * (x * z - w * y), r21 = 2.f * (y * z + w * x);
  const float c = fig_.cos_tilt;
  const float s_sq = r20 * r20 + r21 * r21;  // sin^2(tilt)
  const float s = sqrtf(s_sq);
  // The commanded angular acceleration (torque / inertia), projected the same way.
  const float u_x = torque_f_[0] * inv_ixx_, u_y = torque_f_[1] * inv_iyy_;
  float grow, grow_acc;
  if (s > 0.05f) {
    const float inv_s = 1.f / s;
    grow = (r21 * rates_f_[0] - r20 * rates_f_[1]) * inv_s;
    grow_acc = (r21 * u_x - r20 * u_y) * inv_s;
  } else {
    grow = sqrtf(rp_sq);
    grow_acc = grow > 1e-3f ? (rates_f_[0] * u_x + rates_f_[1] * u_y) / grow : sqrtf(u_x * u_x + u_y * u_y);
  }
  const float ta = att_react_t_;
  const float grow1 = grow + grow_acc * ta;
  float d;  // rad of tilt still to come at most
  if (grow > 0 && grow1 < 0) {
    d = -grow * grow / (2.f * grow_acc);  // the command already turns it within t_a
  } else {
    d = fmaxf(grow * ta + 0.5f * grow_acc * ta * ta + fmaxf(grow1, 0.f) * grow1 * inv_2ang_brake_, 0.f);
  }
  d = fminf(d, 1.5f);  // d >= 0 here
  // cos(tilt + d) = cos cos d - sin sin d, with the Taylor series of cos d and sin d to d^5 (within 0.5%
  // up to 1.5 rad; a larger d fails anyway).
  const float d2 = d * d;
  const float cd = 1.f - 0.5f * d2 * (1.f - d2 * (1.f / 12.f));
  const float sd = d * (1.f - d2 * (1.f / 6.f) * (1.f - d2 * (1.f / 20.f)));
  fig_.cos_tilt_pred = c * cd - s * sd;
  if (fig_.cos_tilt < cos_max_tilt_ || fig_.cos_tilt_pred < cos_max_tilt_) return Fault::kTiltLimit;
  if (rp_sq > max_rate_sq_) return Fault::kRateLimit;
  if (fig_.rate_yaw > max_yaw_rate_) return Fault::kYawRateLimit;
  if (speed_sq > max_speed_sq_) return Fault::kSpeedLimit;
  return Fault::kNone;
}

Fault Envelope::check_command(const float q[4], const float pos[3], const float vel[3], const float sp[3],
                              const float thrust[4], float dt) {
  // Thrust and torque the vehicle gets: the command through a first-order lag (forward Euler, as above). Roll torque -sum y_i T_i, pitch sum x_i T_i
  // (FRD, thrust along -z).
  const float thrust_total = thrust[0] + thrust[1] + thrust[2] + thrust[3];
  const float tau_x = -(arm_y_[0] * thrust[0] + arm_y_[1] * thrust[1] + arm_y_[2] * thrust[2] + arm_y_[3] * thrust[3]);
  const float tau_y = arm_x_[0] * thrust[0] + arm_x_[1] * thrust[1] + arm_x_[2] * thrust[2] + arm_x_[3] * thrust[3];
  const float alpha = fminf(dt * (1.f / kThrustFilterTau), 1.f);
  thrust_f_ += alpha * (thrust_total - thrust_f_);
  torque_f_[0] += alpha * (tau_x - torque_f_[0]);
  torque_f_[1] += alpha * (tau_y - torque_f_[1]);
  fig_.thrust_ratio = thrust_f_ / hover_n_;

  // Acceleration that thrust gives (NED): -T/m along body z (third column of R) plus gravity.
  const float w = q[0], x = q[1], y = q[2], z = q[3];
  const float bz[3] = {2.f * (x * z + w * y), 2.f * (y * z - w * x), 1.f - 2.f * (x * x + y * y)};
  const float k = thrust_f_ * inv_mass_;
  const float acc[3] = {-k * bz[0], -k * bz[1], core::kGravity - k * bz[2]};

  // Where the vehicle is after the reaction time, how fast, and where the cascade stops it.
  const float t = react_t_, half_t2 = 0.5f * react_t_ * react_t_;
  float v1[3], stop[3];
  for (int i = 0; i < 3; ++i) {
    v1[i] = vel[i] + acc[i] * t;
    stop[i] = pos[i] + vel[i] * t + acc[i] * half_t2;
  }
  // Levelling (horizontal): from the predicted tilt, in the direction the thrust leans (-body z).
  {
    const float cp = fig_.cos_tilt_pred > 0.05f ? fig_.cos_tilt_pred : 0.05f;
    // theta_p = acos(c) ~ sqrt(2 (1 - c)) (1 + (1 - c) / 12) (within 1% to 90 deg); -ln(c) by its series
    // in (1 - c) to the 4th power (-3% at 70 deg).
    const float e1 = 1.f - cp;
    const float theta = sqrtf(2.f * e1) * (1.f + e1 * (1.f / 12.f));
    const float t_l = theta * inv_level_rate_;
    const float mlog = e1 * (1.f + e1 * (0.5f + e1 * (1.f / 3.f + e1 * 0.25f)));
    const float dv = core::kGravity * inv_level_rate_ * mlog;
    // Direction the thrust leans: the horizontal part of -body z, |.| = sin(tilt now).
    const float hx = -bz[0], hy = -bz[1];
    const float hn_sq = hx * hx + hy * hy;
    const float inv_hn = hn_sq > 1e-6f ? 1.f / sqrtf(hn_sq) : 0.f;
    const float kx = hx * inv_hn, ky = hy * inv_hn;
    stop[0] += (v1[0] + 0.5f * dv * kx) * t_l;
    stop[1] += (v1[1] + 0.5f * dv * ky) * t_l;
    v1[0] += dv * kx;
    v1[1] += dv * ky;
  }
  const float vxy = sqrtf(v1[0] * v1[0] + v1[1] * v1[1]) * inv_2brake_xy_;
  stop[0] += v1[0] * vxy;
  stop[1] += v1[1] * vxy;
  // Vertical (NED: +z down): a descent is stopped by thrust, a climb by gravity.
  stop[2] += v1[2] * fabsf(v1[2]) * (v1[2] > 0 ? inv_2brake_up_ : inv_2brake_down_);
  const float e[3] = {sp[0] - stop[0], sp[1] - stop[1], sp[2] - stop[2]};
  const float err_sq = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
  fig_.stop_error_sq = err_sq;

  if (has_home_) {
    // Lowest point: now, the stop point, or (descending, but the command already reverses it) the turn
    // during the reaction time.
    float z_low = fmaxf(pos[2], stop[2]);
    if (vel[2] > 0 && v1[2] < 0) z_low = fmaxf(z_low, pos[2] - vel[2] * vel[2] * 0.5f / acc[2]);
    fig_.stop_height = home_z_ - z_low;
  } else {
    fig_.stop_height = NAN;
  }

  if (has_home_ && fig_.stop_height < min_height_) return Fault::kPredictedGround;
  if (err_sq > max_stop_err_sq_) return Fault::kPositionErrorLimit;
  if (thrust_f_ < thr_lo_n_ || thrust_f_ > thr_hi_n_) {
    outside_time_ += dt;
    if (outside_time_ > thr_time_) return Fault::kThrustEnvelope;
  } else {
    outside_time_ = 0;
  }
  return Fault::kNone;
}

}  // namespace nnfc::neural_control
