// The safety envelope of the neural mode: checks, on every control step, that the position cascade could
// still take over and recover if the policy were switched off now. A failed check is a Fault; the
// commander then fails the neural mode over to position mode (mode_status). The checks judge what the vehicle is
// doing (speed, rates, the thrust the policy commands and where that takes the vehicle), not only where
// it already is. README.md beside this file gives the reasoning and the figures.
//
// Before inference (the state the vehicle is in):
//   predicted tilt  the tilt where the cascade would stop the rotation, beyond NN_MAX_TILT: during
//                   t_a = NN_ATT_REACT_T the tilt keeps growing at w with the angular acceleration u the
//                   policy's commanded torque gives (its motor thrusts, the airframe's arms and inertia),
//                   then the cascade brakes at alpha = NN_ANG_BRAKE:
//                   theta + w t_a + u t_a^2 / 2 + w1 |w1| / (2 alpha), w1 = w + u t_a
//   roll/pitch rate |(p, q)| > NN_MAX_RATE                 (a flip shows in rate long before in tilt)
//   yaw rate        |r| > NN_MAX_YAW_RATE
//   speed           |v| > NN_MAX_SPEED
// After inference (the command the policy gives, before it reaches the motors):
//   predicted stop  the point where the cascade would stop the vehicle if it took over now is more than
//                   NN_MAX_POS_ERR from the setpoint, or lower than NN_MIN_HGT above the takeoff point.
//                   A setpoint farther than that (on entry, or one that jumped by more than
//                   kSetpointJump in a step while the vehicle was tracking: predicted stop within
//                   NN_MAX_POS_ERR the step before; an offboard step, a far eval start) is not a fault in
//                   itself: the bound is then the closest the vehicle has come to it since, plus
//                   kFarSetpointSlack, never below NN_MAX_POS_ERR nor above 2 NN_MAX_POS_ERR; a policy
//                   that turns away trips once it is that much past its best, and once within
//                   NN_MAX_POS_ERR - kFarSetpointSlack the bound is NN_MAX_POS_ERR.
//   thrust          the total thrust command (low-passed) stays outside [NN_THR_MIN, NN_THR_MAX] x hover
//                   for longer than NN_THR_TIME
//
// The predicted stop: during the reaction time t_r (NN_REACT_T: one control step, the estimate's
// latency, the motors' lag and the cascade's first response) the vehicle keeps the acceleration the
// policy's command gives it, a = -T/m * body_z + g (T the low-passed total thrust command, m and the
// thrust limits from the airframe); then the cascade brakes at a constant deceleration b:
//   v1 = v + a t_r,  p1 = p + v t_r + a t_r^2 / 2,  p_stop = p1 + v1 |v1| / (2 b)   (per direction)
// Horizontally the cascade first has to level the vehicle: from the predicted tilt theta_p at
// w_l = NN_LEVEL_RATE, for t_l = theta_p / w_l, holding its height (T cos = m g), which adds
// dv = (g / w_l) (-ln cos theta_p) of speed in the tilt's direction, (v1 + dv / 2) t_l of distance,
// before the braking starts (from v1 + dv).
// Braking is at a constant deceleration b = NN_BRAKE_ACC, capped by what the airframe can do: stopping a
// descent needs thrust above weight, at most half of (T_max / (m g) - 1) g is counted on; stopping a climb
// relies on gravity (the cascade keeps a minimum thrust), at most g / 2 is counted on.
// The lowest point is the stop point, or, descending when the command turns the descent within t_r, the
// turn: at most v_z t_r / 2 below the position now.
//
// Cost (the checks run on every gyro sample; README.md has the figures): every limit is precomputed in
// configure() as the quantity compared (squares, reciprocals, products); speeds and rates are compared
// squared; the only square roots are |sin(tilt)|, sqrt(n) for the tilt and the horizontal braking speed,
// the only divisions 1 / sin(tilt) and the levelling's Pade. The tilt comes from the quaternion as
// 2 asin(sqrt(x^2 + y^2)) by a series (no acos/atan); the predicted tilt is compared as an angle, so no
// cos/sin of the prediction. check_state derives the attitude once and keeps what check_command needs.
#pragma once
#include <math.h>
#include <stdint.h>

#include "core/airframe.h"
#include "core/params.h"
#include "modules/neural_control/neural_fault.h"

namespace nnfc::neural_control {

// Time constant of the low-pass on the total thrust command: about the motors' own lag, so the filtered
// value is close to the thrust the vehicle produces, and a policy's step-to-step chatter averages out.
inline constexpr float kThrustFilterTau = 0.03f;  // s
// Time constant of the low-pass on the body rates the rate limits judge: a sustained rotation (a flip, a
// divergence) passes within tens of milliseconds, while a policy's limit cycle at the control rate
// (hundreds of deg/s for a few milliseconds, a fraction of a degree of attitude) does not count.
inline constexpr float kRateFilterTau = 0.02f;  // s

// The figures of the last checked step, for tests and tools (how close a flight came to each limit).
struct EnvelopeFigures {
  float cos_tilt = 1;       // now
  float cos_tilt_pred = 1;  // predicted (where the cascade stops the rotation)
  // Squares where the checks compare squares (no square root on the target for a figure).
  float rate_rp_sq = 0;     // (rad/s)^2, low-passed (kRateFilterTau)
  float rate_yaw = 0;       // rad/s, absolute, low-passed
  float speed_sq = 0;       // (m/s)^2
  float stop_error_sq = 0;  // m^2, |setpoint - predicted stop|^2
  float stop_height = 0;    // m above the takeoff point, lowest point of the predicted stop (NAN: no takeoff point)
  float thrust_ratio = 1;   // low-passed total thrust command / hover thrust
};

class Envelope {
 public:
  static constexpr float kSetpointJump = 0.5f;      // m in one control step: a new target, not a trajectory
  static constexpr float kFarSetpointSlack = 0.5f;  // m past the closest approach to a far setpoint
  // Reads the NN_* limits and the airframe (mass, thrust, arms, inertia) into precomputed form: squares,
  // reciprocals and products of limits, so that the checks multiply and compare.
  void configure(const core::Params& params, const core::Airframe& airframe);
  // On mode entry: the thrust filter starts at hover (the cascade was flying), the thrust timer at 0.
  // home_z: the takeoff point's z (NED, m); NAN: none known, no floor check.
  void reset(float home_z);

  // The state checks. q: (w, x, y, z) body FRD -> world NED, unit; vel NED; rates body FRD; dt: s since
  // the last step. On success it also prepares the levelling that check_command adds (it depends on
  // the state only).
  Fault check_state(const float q[4], const float vel[3], const float rates[3], float dt);
  // The command checks, in the attitude check_state of the same step was given (before it: level).
  // thrust: the policy's thrust per motor this step (N, motors in the airframe's order, 4 of them); pos,
  // vel, setpoint NED; dt as above.
  Fault check_command(const float pos[3], const float vel[3], const float setpoint[3], const float thrust[4], float dt);
  // The external force (NED, N; the estimator's estimate) whose horizontal acceleration the prediction
  // adds while the command holds and the vehicle levels, so that a policy tilted into a push is not taken
  // for one accelerating away; at most kMaxExtfTilt g (g / 2) per axis, against a wrong estimate. nullptr: none (also
  // until the first call, and after reset()).
  void set_external_force(const float* force_ned);

  // Made up from the state the checks keep (the hot path stores no figure it already has).
  EnvelopeFigures figures() const;
  float min_height() const { return min_height_; }
  float hover_thrust() const { return hover_n_; }

 private:
  // Limits (precomputed from the parameters).
  float max_tilt_ = 1.f;  // rad, on check_state's series of the tilt (envelope.cpp)
  float att_react_t_ = 0, half_att_react_t2_ = 0, inv_2ang_brake_ = 0;  // s, s^2 / 2, 1 / (2 alpha)
  float inv_level_rate_ = 0, level_a_ = 0, level_b_ = 0;                // 1 / w_l; g / (2 w_l) x 1/2, x 1/20
  float max_rate_sq_ = 0, max_yaw_rate_ = 0, max_speed_sq_ = 0, max_stop_err_sq_ = 0;
  float min_height_ = 0, react_t_ = 0, half_react_t_ = 0, half_react_t2_ = 0;  // m, s, s, s^2
  float inv_2brake_xy_ = 0, inv_2brake_up_ = 0, neg_inv_2brake_down_ = 0;      // 1 / (2 b); descent negated
  float thr_mid_n_ = 0, thr_half_n_ = 0, thr_time_ = 0;  // the band's middle and half width (N), s
  float inv_mass_ = 0, two_inv_mass_ = 0, hover_n_ = 0;
  float roll_acc_[4] = {}, pitch_acc_[4] = {};  // rad/s^2 per N of each motor: -y_i / Ixx, x_i / Iyy
  // State.
  float home_z_ = 0;
  float floor_z_ = INFINITY;  // NED z of the floor: home_z - NN_MIN_HGT; +infinity without a takeoff point
  bool has_home_ = false;
  float thrust_f_ = 0;            // N, low-passed total thrust command
  float rates_f_[3] = {0, 0, 0};  // rad/s, low-passed body rates
  float ang_acc_f_[2] = {0, 0};   // rad/s^2, low-passed roll and pitch acceleration of the command
  float outside_time_ = 0;        // s the filtered thrust has been outside the band
  // From check_state for check_command: (R02, R12) / 2 (body z in world, horizontal), 2 / sin(tilt now)
  // (capped near level; for the levelling's direction).
  float lean_[2] = {0, 0}, two_inv_sin_tilt_ = 0;
  float ext_a_[2] = {0, 0};  // m/s^2, from set_external_force
  // Figures the checks do not keep otherwise.
  float cos_tilt_ = 1, tilt_pred_ = 0, speed_sq_ = 0, stop_error_sq_ = 0;  // tilt_pred_: rad
  float low_z_ = 0;                                                        // NED z of the lowest predicted point
  // The far-setpoint bound: the closest squared distance to the setpoint since entry or its last jump;
  // anchor_: take the next distance as it (after reset()); far_dist_sq_: (NN_MAX_POS_ERR - slack)^2,
  // far_cap_sq_: (2 NN_MAX_POS_ERR)^2, the most the bound grows to.
  float min_dist_sq_ = 0, far_dist_sq_ = 0, far_cap_sq_ = 0, last_sp_[3] = {0, 0, 0}, prev_stop_err_sq_ = 0;
  bool anchor_ = true;
};

}  // namespace nnfc::neural_control
