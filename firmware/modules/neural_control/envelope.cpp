#include "modules/neural_control/envelope.h"

#include <math.h>

#include "core/math.h"
#include "modules/neural_control/observation.h"

namespace nnfc::neural_control {

namespace {
// The tilt from n = sin^2(tilt / 2) = x^2 + y^2 of the quaternion, 2 asin(sqrt(n)), by its series
// sqrt(n) (2 + n / 3 + 3 n^2 / 20 + ...) with the last term raised so that it is exact at 90 deg
// (n = 1/2: c = 4 (pi / sqrt(2) - 2 - 1/6) = 0.219): up to 90 deg it is high by at most 0.15% (the
// prediction errs early), beyond 90 deg low (146 deg at 180).
constexpr float kTiltSeriesN2 = 4.f * (3.1415926536f / 1.4142135624f - 2.f - 1.f / 6.f);
inline float tilt_series(float n) { return sqrtf(n) * (2.f + n * (1.f / 3.f + n * kTiltSeriesN2)); }
}  // namespace

void Envelope::configure(const core::Params& p, const core::Airframe& airframe) {
  auto v = [&](const char* name) { return p.get(p.find(name)); };
  constexpr float kDeg = core::kPi / 180.f;
  const float g = core::kGravity;
  // One threshold for the tilt now and the predicted one, on the series of check_state: up to 90 deg the
  // limit itself (the series is high there, so the tilt now passes it first), beyond that the series'
  // value at the limit (the series is monotonic in n and low there: the same n, or an earlier fault).
  const float max_tilt = v("NN_MAX_TILT") * kDeg;
  const float n_max = sinf(0.5f * max_tilt) * sinf(0.5f * max_tilt);
  max_tilt_ = fminf(max_tilt, tilt_series(n_max));
  att_react_t_ = v("NN_ATT_REACT_T");
  half_att_react_t2_ = 0.5f * att_react_t_ * att_react_t_;
  inv_2ang_brake_ = 0.5f / (v("NN_ANG_BRAKE") * kDeg);
  inv_level_rate_ = 1.f / (v("NN_LEVEL_RATE") * kDeg);
  level_a_ = 0.5f * g * inv_level_rate_ * 0.5f;  // (g / w_l) / 2 times the Pade's 1/2 and 1/20
  level_b_ = 0.5f * g * inv_level_rate_ * (1.f / 20.f);
  const float rate = v("NN_MAX_RATE") * kDeg;
  max_rate_sq_ = rate * rate;
  max_yaw_rate_ = v("NN_MAX_YAW_RATE") * kDeg;
  const float speed = v("NN_MAX_SPEED");
  max_speed_sq_ = speed * speed;
  const float err = v("NN_MAX_POS_ERR");
  max_stop_err_sq_ = err * err;
  const float near = fmaxf(err - kFarSetpointSlack, 0.f);
  far_dist_sq_ = near * near;
  far_cap_sq_ = 4.f * err * err;
  min_height_ = v("NN_MIN_HGT");
  react_t_ = v("NN_REACT_T");
  half_react_t_ = 0.5f * react_t_;
  half_react_t2_ = half_react_t_ * react_t_;

  // Airframe: hover thrust and the largest total thrust (the policy's motors push along -body z, as the
  // policy interface has it).
  const float mass = airframe.mass > 0 ? airframe.mass : 1.f;
  hover_n_ = mass * g;
  two_inv_mass_ = 2.f / mass;
  inv_mass_ = 1.f / mass;
  float t_max = 0;
  for (int i = 0; i < airframe.num_motors; ++i) t_max += airframe.motors[i].max_thrust;
  // Angular acceleration per newton of each motor: roll -y_i / Ixx, pitch x_i / Iyy (FRD, thrust along -z).
  const float inv_ixx = airframe.inertia[0] > 0 ? 1.f / airframe.inertia[0] : 0.f;
  const float inv_iyy = airframe.inertia[1] > 0 ? 1.f / airframe.inertia[1] : 0.f;
  for (int i = 0; i < 4; ++i) {
    const bool has = i < airframe.num_motors;
    roll_acc_[i] = has ? -airframe.motors[i].position[1] * inv_ixx : 0.f;
    pitch_acc_[i] = has ? airframe.motors[i].position[0] * inv_iyy : 0.f;
  }
  // Braking the cascade is counted on: NN_BRAKE_ACC, but never more than half of what the airframe can
  // do. Stopping a descent takes thrust above weight (T_max / m - g); stopping a climb only gravity,
  // since the cascade keeps a minimum collective thrust (MPC_THR_MIN).
  const float brake = v("NN_BRAKE_ACC");
  const float up_phys = 0.5f * (t_max * inv_mass_ - g);
  const float brake_up = fmaxf(fminf(brake, up_phys), 0.1f);  // an airframe that cannot hover: 0.1 m/s^2
  const float brake_down = fminf(brake, 0.5f * g);
  inv_2brake_xy_ = 0.5f / brake;
  inv_2brake_up_ = 0.5f / brake_up;
  neg_inv_2brake_down_ = -0.5f / brake_down;

  const float thr_lo = v("NN_THR_MIN") * hover_n_, thr_hi = v("NN_THR_MAX") * hover_n_;
  thr_mid_n_ = 0.5f * (thr_lo + thr_hi);
  thr_half_n_ = 0.5f * (thr_hi - thr_lo);
  thr_time_ = v("NN_THR_TIME");
  floor_z_ = has_home_ ? home_z_ - min_height_ : INFINITY;
}

void Envelope::reset(float home_z) {
  has_home_ = isfinite(home_z);
  home_z_ = has_home_ ? home_z : 0.f;
  floor_z_ = has_home_ ? home_z_ - min_height_ : INFINITY;
  low_z_ = home_z_;
  thrust_f_ = hover_n_;
  outside_time_ = 0;
  rates_f_[0] = rates_f_[1] = rates_f_[2] = 0;
  ang_acc_f_[0] = ang_acc_f_[1] = 0;
  ext_a_[0] = ext_a_[1] = 0;
  two_inv_sin_tilt_ = 0;
  lean_[0] = lean_[1] = 0;
  cos_tilt_ = 1;
  tilt_pred_ = 0;
  speed_sq_ = stop_error_sq_ = 0;
  anchor_ = true;  // the far-setpoint bound starts from the distance at the first command check
  prev_stop_err_sq_ = 0;
}

EnvelopeFigures Envelope::figures() const {
  EnvelopeFigures f;
  f.cos_tilt = cos_tilt_;
  f.cos_tilt_pred = cosf(tilt_pred_);
  f.rate_rp_sq = rates_f_[0] * rates_f_[0] + rates_f_[1] * rates_f_[1];
  f.rate_yaw = fabsf(rates_f_[2]);
  f.speed_sq = speed_sq_;
  f.stop_error_sq = stop_error_sq_;
  f.stop_height = has_home_ ? home_z_ - low_z_ : NAN;
  f.thrust_ratio = thrust_f_ / hover_n_;
  return f;
}

Fault Envelope::check_state(const float q[4], const float vel[3], const float rates[3], float dt) {
  // Inputs into registers first (the filters' stores could alias them).
  const float w = q[0], x = q[1], y = q[2], z = q[3];
  const float vx = vel[0], vy = vel[1], vz = vel[2];
  const float wx_in = rates[0], wy_in = rates[1], wz_in = rates[2];

  // The attitude: cos(tilt) = R22; the third row of R (world z in body) and column (body z in world), the
  // horizontal parts halved (the factor 2 folds into the constants), share four products.
  const float n = x * x + y * y;  // sin^2(tilt / 2)
  const float c = 1.f - 2.f * n;
  const float xz = x * z, wy = w * y, yz = y * z, wx = w * x;
  const float h20 = xz - wy, h21 = yz + wx;           // (R20, R21) / 2
  const float s_half = sqrtf(h20 * h20 + h21 * h21);  // sin(tilt) / 2
  const float inv_s_half = 1.f / fmaxf(s_half, 5e-4f);
  const float tilt = tilt_series(n);
  cos_tilt_ = c;
  lean_[0] = xz + wy;  // (R02, R12) / 2, for check_command
  lean_[1] = yz - wx;
  two_inv_sin_tilt_ = inv_s_half;

  // Forward-Euler step of the low-pass (dt is a control step, far below the time constant; capped at 1).
  const float beta = fminf(dt * (1.f / kRateFilterTau), 1.f);
  const float p = rates_f_[0] += beta * (wx_in - rates_f_[0]);
  const float qr = rates_f_[1] += beta * (wy_in - rates_f_[1]);
  const float r = rates_f_[2] += beta * (wz_in - rates_f_[2]);
  const float rp_sq = p * p + qr * qr;
  const float speed_sq = vx * vx + vy * vy + vz * vz;
  speed_sq_ = speed_sq;

  // Predicted tilt. d/dt cos(tilt) = d/dt R22 = R20 w_y - R21 w_x, so the tilt grows at
  // (R21 w_x - R20 w_y) / sin(tilt), the commanded angular acceleration u likewise; near level (below
  // 2.9 deg), where that is undefined, at |(w_x, w_y)| and |u| (the most either can be).
  const float u_x = ang_acc_f_[0], u_y = ang_acc_f_[1];
  float grow, grow_acc;
  if (s_half > 0.025f) {
    grow = (h21 * p - h20 * qr) * inv_s_half;
    grow_acc = (h21 * u_x - h20 * u_y) * inv_s_half;
  } else {
    grow = sqrtf(rp_sq);
    grow_acc = sqrtf(u_x * u_x + u_y * u_y);
  }
  const float grow1 = grow + grow_acc * att_react_t_;
  float d;  // rad of tilt still to come at most
  if (grow > 0 && grow1 < 0) {
    d = -grow * grow / (2.f * grow_acc);  // the command already turns it within t_a
  } else {
    d = fmaxf(grow * att_react_t_ + grow_acc * half_att_react_t2_ + fmaxf(grow1, 0.f) * grow1 * inv_2ang_brake_, 0.f);
  }
  const float tilt_pred = tilt + d;
  tilt_pred_ = tilt_pred;
  if (tilt_pred > max_tilt_) return Fault::kTiltLimit;  // d >= 0: the tilt now too
  if (rp_sq > max_rate_sq_) return Fault::kRateLimit;
  if (fabsf(r) > max_yaw_rate_) return Fault::kYawRateLimit;
  if (speed_sq > max_speed_sq_) return Fault::kSpeedLimit;
  return Fault::kNone;
}

void Envelope::set_external_force(const float* f) {
  const float most = kMaxExtfTilt * core::kGravity;  // the most push the module's tilt holds, too
  for (int i = 0; i < 2; ++i) ext_a_[i] = f ? core::clamp(f[i] * inv_mass_, -most, most) : 0.f;
}

Fault Envelope::check_command(const float pos[3], const float vel[3], const float sp[3], const float thrust[4],
                              float dt) {
  // Inputs into registers first (the filters' stores could alias them).
  const float t0 = thrust[0], t1 = thrust[1], t2 = thrust[2], t3 = thrust[3];
  const float px = pos[0], py = pos[1], pz = pos[2], vx = vel[0], vy = vel[1], vz = vel[2];
  const float spx = sp[0], spy = sp[1], spz = sp[2];

  // Thrust and angular acceleration the vehicle gets: the command through a first-order lag (forward
  // Euler, as above).
  const float alpha = fminf(dt * (1.f / kThrustFilterTau), 1.f);
  const float thrust_f = thrust_f_ += alpha * ((t0 + t1 + t2 + t3) - thrust_f_);
  const float u_x = roll_acc_[0] * t0 + roll_acc_[1] * t1 + roll_acc_[2] * t2 + roll_acc_[3] * t3;
  const float u_y = pitch_acc_[0] * t0 + pitch_acc_[1] * t1 + pitch_acc_[2] * t2 + pitch_acc_[3] * t3;
  ang_acc_f_[0] += alpha * (u_x - ang_acc_f_[0]);
  ang_acc_f_[1] += alpha * (u_y - ang_acc_f_[1]);

  // The attitude check_state was given: body z in world (third column of R), the horizontal part halved.
  const float h02 = lean_[0], h12 = lean_[1], c = cos_tilt_;

  // Levelling from check_state's predicted tilt theta_p: t_l = theta_p / w_l, and (g / w_l) (-ln cos
  // theta_p) of speed in the direction the thrust leans, -(R02, R12) / sin(tilt). -ln cos theta =
  // theta^2 (1/2 - theta^2 / 20) / (1 - 4 theta^2 / 15) (Pade of its series; -0.9% at 65 deg), theta_p
  // capped at 89 deg.
  const float tilt_pred = tilt_pred_, tl = tilt_pred * inv_level_rate_;
  const float u = fminf(tilt_pred * tilt_pred, 2.41f);
  // Half the levelling speed per unit of -(R02, R12) / 2 (g / (2 w_l) folded into the numerator).
  const float half_lv = u * (level_a_ - u * level_b_) / (1.f - u * (4.f / 15.f)) * two_inv_sin_tilt_;

  // During the reaction time t the vehicle keeps the thrust's acceleration (NED), -T/m along body z
  // plus gravity; then it levels; then the cascade brakes it. Horizontally everything goes along
  // (R02, R12): with k = 2 T / m, acceleration -k h; levelling speed -lv h.
  const float t = react_t_, ht2 = half_react_t2_;
  const float k = thrust_f * two_inv_mass_;
  const float a_t = k * t + half_lv, a_ht2 = k * ht2;
  // The external force's acceleration acts through the reaction time and the levelling too.
  const float ax = ext_a_[0], ay = ext_a_[1], hl = 0.5f * tl, te = t + hl;
  const float v1x = vx - h02 * a_t + ax * te, v1y = vy - h12 * a_t + ay * te;  // halfway through the levelling
  float sx = px + vx * t - h02 * a_ht2 + ax * ht2 + v1x * tl;
  float sy = py + vy * t - h12 * a_ht2 + ay * ht2 + v1y * tl;
  const float v2x = v1x - h02 * half_lv + ax * hl, v2y = v1y - h12 * half_lv + ay * hl;
  const float acc_z = core::kGravity - 0.5f * k * c;
  const float v2z = vz + acc_z * t;
  float sz = pz + vz * t + acc_z * ht2;
  const float vxy = sqrtf(v2x * v2x + v2y * v2y) * inv_2brake_xy_;
  sx += v2x * vxy;
  sy += v2y * vxy;
  // Vertical (NED: +z down): a descent is stopped by thrust, a climb by gravity.
  sz += v2z * v2z * (v2z > 0 ? inv_2brake_up_ : neg_inv_2brake_down_);
  const float ex = spx - sx, ey = spy - sy, ez = spz - sz;
  const float err_sq = ex * ex + ey * ey + ez * ez;
  stop_error_sq_ = err_sq;
  // The bound on it: NN_MAX_POS_ERR, or for a setpoint farther than that (on entry, or after it jumped
  // by kSetpointJump in one step) the closest distance to it since, plus kFarSetpointSlack.
  const float jx = spx - last_sp_[0], jy = spy - last_sp_[1], jz = spz - last_sp_[2];
  last_sp_[0] = spx, last_sp_[1] = spy, last_sp_[2] = spz;
  const float dx = spx - px, dy = spy - py, dz = spz - pz;
  const float dist_sq = dx * dx + dy * dy + dz * dz;
  // A jump re-anchors only while the vehicle was tracking (the previous step's predicted stop within
  // NN_MAX_POS_ERR): a target that keeps jumping ahead of a lagging policy does not.
  const bool tracking = prev_stop_err_sq_ <= max_stop_err_sq_;
  prev_stop_err_sq_ = err_sq;
  if (anchor_ || (tracking && jx * jx + jy * jy + jz * jz > kSetpointJump * kSetpointJump) || dist_sq < min_dist_sq_)
    min_dist_sq_ = dist_sq;
  anchor_ = false;
  float stop_err_limit_sq = max_stop_err_sq_;
  if (min_dist_sq_ > far_dist_sq_) {  // only then can the closest distance plus the slack exceed the limit
    const float far = sqrtf(min_dist_sq_) + kFarSetpointSlack;
    stop_err_limit_sq = fminf(fmaxf(far * far, max_stop_err_sq_), far_cap_sq_);
  }

  // Lowest point: the stop point, or the turn during the reaction time when descending and the command
  // already reverses it; that turn is at most v t_r / 2 below (v t* / 2, turning at t* < t_r), which is
  // also never below the point after t_r when it does not turn. Without a takeoff point the floor is at
  // +infinity (no check).
  const float z_low = fmaxf(sz, pz + fmaxf(vz, 0.f) * half_react_t_);
  low_z_ = z_low;
  if (z_low > floor_z_) return Fault::kPredictedGround;
  if (err_sq > stop_err_limit_sq) return Fault::kPositionErrorLimit;
  if (fabsf(thrust_f - thr_mid_n_) > thr_half_n_) {  // outside [NN_THR_MIN, NN_THR_MAX] x hover
    outside_time_ += dt;
    if (outside_time_ > thr_time_) return Fault::kThrustEnvelope;
  } else {
    outside_time_ = 0;
  }
  return Fault::kNone;
}

}  // namespace nnfc::neural_control
