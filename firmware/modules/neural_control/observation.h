// The policy's 15 observations (CONVENTIONS.md, PX4 mc_nn_control / Aerial Gym), built from the flight
// stack's NED/FRD state:
//   [0..2]  position error setpoint - position, world ENU
//   [3..8]  first two rows of R (body FLU -> world ENU), row-major
//   [9..11] velocity, world ENU
//   [12..14] angular velocity, body FLU
// With M = F P (NED -> ENU: (y, x, -z)) and F = diag(1, -1, -1) (FRD <-> FLU), R_ENU = M R_NED F, so
// row 0 of R_ENU is (R10, -R11, -R12) and row 1 is (R00, -R01, -R02) of R_NED; only those six entries of
// R_NED are computed from the quaternion.
#pragma once
#include <math.h>

#include "core/math.h"
#include "msg/external_force_estimate.h"

namespace nnfc::neural_control {

inline constexpr int kObservationSize = 15;
inline constexpr int kActionSize = 4;

// q: (w, x, y, z) body FRD -> world NED, unit. pos, vel, setpoint: NED. rates: body FRD.
inline void build_observation(const float q[4], const float pos[3], const float vel[3], const float rates[3],
                              const float setpoint[3], float obs[kObservationSize]) {
  const float w = q[0], x = q[1], y = q[2], z = q[3];
  obs[0] = setpoint[1] - pos[1];
  obs[1] = setpoint[0] - pos[0];
  obs[2] = pos[2] - setpoint[2];
  // R_NED rows 0 and 1 (Hamilton, unit quaternion).
  const float r00 = 1.f - 2.f * (y * y + z * z), r01 = 2.f * (x * y - w * z), r02 = 2.f * (x * z + w * y);
  const float r10 = 2.f * (x * y + w * z), r11 = 1.f - 2.f * (x * x + z * z), r12 = 2.f * (y * z - w * x);
  obs[3] = r10;
  obs[4] = -r11;
  obs[5] = -r12;
  obs[6] = r00;
  obs[7] = -r01;
  obs[8] = -r02;
  obs[9] = vel[1];
  obs[10] = vel[0];
  obs[11] = -vel[2];
  obs[12] = rates[0];
  obs[13] = -rates[1];
  obs[14] = -rates[2];
}

// The observation in the setpoint's heading frame (CONVENTIONS.md, "Heading"): a policy trained to hold
// ENU yaw 0 then holds ENU yaw psi. Position error and velocity rotate about the vertical by -psi, the
// attitude rows by R_z(-psi) (rows 0 and 1 of R mix; row 2 is unchanged); body rates stay as they are.
inline void rotate_observation_heading(float obs[kObservationSize], float psi_enu) {
  const float c = cosf(psi_enu), s = sinf(psi_enu);
  const int pairs[2][2] = {{0, 1}, {9, 10}};
  for (int k = 0; k < 2; ++k) {
    const float x = obs[pairs[k][0]], y = obs[pairs[k][1]];
    obs[pairs[k][0]] = c * x + s * y;
    obs[pairs[k][1]] = -s * x + c * y;
  }
  for (int j = 0; j < 3; ++j) {
    const float r0 = obs[3 + j], r1 = obs[6 + j];
    obs[3 + j] = c * r0 + s * r1;
    obs[6 + j] = -s * r0 + c * r1;
  }
}
// A NED heading (0 north, clockwise) as the policy's ENU yaw (0 east, counter-clockwise).
inline float enu_yaw_of_ned_heading(float heading_ned) { return 1.5707963268f - heading_ned; }
// NED heading of a unit quaternion (body FRD -> world NED).
inline float ned_heading(const float q[4]) {
  return atan2f(2.f * (q[0] * q[3] + q[1] * q[2]), 1.f - 2.f * (q[2] * q[2] + q[3] * q[3]));
}

// The heading the policy holds (NED, rad, in [-pi, pi]) moved toward the setpoint's `target` by at most
// rate x dt (rate in rad/s; rate <= 0: at once), the short way round: handed a 180 deg heading error at
// once, a policy turns as fast as it can (lmf_ppo: past NN_MAX_YAW_RATE, a failsafe). neural_control.cpp
// steps it with NN_YAW_SLEW on every control step; the deployed eval (learn/evaluate.cpp) the same.
inline float slew_heading(float hold, float target, float rate, float dt) {
  float d = target - hold;
  if (d > core::kPi || d < -core::kPi) d -= 2.f * core::kPi * floorf(d * (0.5f / core::kPi) + 0.5f);
  const float m = rate * dt;
  if (rate > 0.f) d = d > m ? m : (d < -m ? -m : d);
  hold += d;
  if (hold > core::kPi) hold -= 2.f * core::kPi;
  if (hold < -core::kPi) hold += 2.f * core::kPi;
  return hold;
}

// Leaning into a push (NN_EXTF_K): the horizontal setpoint (NED) moved by -F / (mass k), F the estimated
// external force (NED, N), so that a policy whose position loop has stiffness k (1/s^2) answers F as it
// happens. At most kMaxExtfShiftM per axis, against a wrong estimate: one std of the suite's 2 N gusts is
// 0.12 m on the x500 with k 10 and 0.32 m on the lmf with k 5 (a 0.3 m limit cost lmf_ppo a third of the
// gain). The module, the trainer (learn/position_task.cpp) and the deployed eval all lean with this.
inline constexpr float kMaxExtfShiftM = 1.f;
inline void lean_setpoint(float sp[3], const float force_ned[3], float mass, float k) {
  for (int i = 0; i < 2; ++i) sp[i] -= core::clamp(force_ned[i] / (mass * k), -kMaxExtfShiftM, kMaxExtfShiftM);
}
// Tilting into a push (NN_EXTF_TILT): the attitude q (body FRD -> NED) the policy sees is pre-rotated by
// the tilt that holds gain x the estimated force F at hover: q_seen = conj(q_c) q, q_c the shortest
// rotation from NED down to h = (gain F_x, gain F_y, mass g + gain F_z), the weight and the push that the
// thrust holds. A policy holding level in what it sees then leans its thrust against F as fast as its
// attitude loop turns, where the setpoint lean above waits for its position loop. Any policy, none trained
// for it (models/README.md: PX4's in gusts). At most kMaxExtfTilt (tan) per axis of the weight and the
// weight x (1 +- kMaxExtfLift) down, against a wrong estimate.
inline constexpr float kMaxExtfTilt = 0.5f;  // tan(26.6 deg): a 6 N push on the x500
// The push's down part counts: a gust that lifts leaves less thrust to lean, so the same sideways push
// takes more tilt (lmf, 2 N gusts: the worst overshoot 0.107 -> 0.072 m with it, models/README.md).
inline constexpr float kMaxExtfLift = 0.5f;
// h = (gain F_x, gain F_y, w + gain F_z) within those bounds, w the weight (N).
inline void tilt_force(float h[3], const float force_ned[3], float w, float gain) {
  for (int i = 0; i < 2; ++i) h[i] = core::clamp(gain * force_ned[i], -kMaxExtfTilt * w, kMaxExtfTilt * w);
  h[2] = core::clamp(w + gain * force_ned[2], (1.f - kMaxExtfLift) * w, (1.f + kMaxExtfLift) * w);
}
// q pre-rotated by the tilt that holds h (h[2] > 0).
inline void tilt_attitude_holding(float q[4], const float h[3]) {
  // q_c = (s, -hy, hx, 0) / sqrt(2 n s) with n = |h|, s = n + hz (> 0); written out, its conjugate
  // (a, b, c, 0) times q: a fifth of the flash of the general Quat::from_two_vectors and product.
  const float w = h[2];
  const float n = sqrtf(h[0] * h[0] + h[1] * h[1] + w * w), s = n + w;
  const float r = 1.f / sqrtf(2.f * n * s);
  const float a = s * r, b = h[1] * r, c = -h[0] * r;
  const float qw = q[0], qx = q[1], qy = q[2], qz = q[3];
  q[0] = a * qw - b * qx - c * qy;
  q[1] = a * qx + b * qw + c * qz;
  q[2] = a * qy - b * qz + c * qw;
  q[3] = a * qz + b * qy - c * qx;
}
// The tilt's turn: as the push changes the tilted frame turns, and a policy that saw the body's rates would
// damp the very turn that follows it. The rates it sees are relative to the tilted frame instead,
// w_seen = w - R^T w_c, w_c the x and y of h x dh / |h|^2 (NED), dh/dt the finite difference of h
// low-passed over kTiltRateTauS (the estimate's noise, differenced). In the suite's 2 N gusts lmf_ppo's
// worst overshoot with the tilt went 0.22 -> 0.156 m (neural_control/README.md), its hold std at rest +0.0005.
inline constexpr float kTiltRateTauS = 0.02f;
// The tilt follows h low-passed over kTiltTauS (on top of the estimator's EXF_TAU): the simulator's gusts
// change within the policy's reaction, and a tilt that chases them works the motors for little position
// (an lmf config trained with it, suite gusts: mean |du| 0.0037 -> 0.0023, worst overshoot 0.099 -> 0.094 m;
// policies not trained with it hold gusts less well: PX4's 0.144 -> 0.281 m; neural_control/README.md).
inline constexpr float kTiltTauS = 0.07f;
struct TiltRate {
  float h[3] = {0, 0, 0};  // h low-passed over kTiltTauS, N: the h the tilt holds
  float turn[2] = {0, 0};  // w_c's x and y, rad/s (NED)
  bool primed = false;     // h holds a sample (the first one gives no rate)
};
// A new h (the first one as it is), low-passed into s.h, and s.h's turn over dt, low-passed too:
// turn += dt / (tau + dt) (s.h x ds.h / (|s.h|^2 dt) - turn), as w_c.
inline void update_tilt_rate(TiltRate& s, const float h_in[3], float dt) {
  if (!s.primed) {
    for (int i = 0; i < 3; ++i) s.h[i] = h_in[i];
    s.primed = true;
    return;
  }
  float d[3];
  const float a = dt / (kTiltTauS + dt);
  for (int i = 0; i < 3; ++i) s.h[i] += d[i] = a * (h_in[i] - s.h[i]);
  const float* h = s.h;
  const float k = 1.f / (kTiltRateTauS + dt), kn = k / (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  s.turn[0] += (h[1] * d[2] - h[2] * d[1]) * kn - dt * k * s.turn[0];
  s.turn[1] += (h[2] * d[0] - h[0] * d[2]) * kn - dt * k * s.turn[1];
}
// The body rates wb (FRD, rad/s) made relative to the tilt's turn: wb - R^T w_c, q the body's attitude
// (FRD -> NED) and R its matrix, of which w_c (no z) needs the first two rows.
inline void relative_rates(const TiltRate& s, const float q[4], float wb[3]) {
  const float cx = s.turn[0], cy = s.turn[1];
  const float qw = q[0], qx = q[1], qy = q[2], qz = q[3];
  wb[0] -= (1.f - 2.f * (qy * qy + qz * qz)) * cx + 2.f * (qx * qy + qw * qz) * cy;
  wb[1] -= 2.f * (qx * qy - qw * qz) * cx + (1.f - 2.f * (qx * qx + qz * qz)) * cy;
  wb[2] -= 2.f * (qx * qz + qw * qy) * cx + 2.f * (qy * qz - qw * qx) * cy;
}

// The push as the module and the deployed eval take it from the estimator's topic: a valid estimate no
// older than its kStaleAfterUs at `now_us`, else none. With one, the setpoint leaned (k > 0), and the
// attitude tilted and the rates w made relative to the tilt's turn (gain > 0; tr carries the turn from the
// last step, dt > 0 s ago); returns the force (NED, N) for the envelope's prediction, nullptr: none.
inline const float* apply_external_force(const msg::external_force_estimate_s& f, uint64_t now_us, float mass, float k,
                                         float gain, float dt, TiltRate& tr, float sp[3], float q[4], float w[3]) {
  const bool fresh = f.valid && now_us - f.timestamp <= msg::external_force_estimate_s::kStaleAfterUs;
  // dt 0 (the mode's entry), no estimate or no tilt: the turn starts afresh at the next sample.
  if (tr.primed && (!fresh || !(gain > 0.f) || !(dt > 0.f))) tr = {};
  if (!fresh) return nullptr;
  if (k > 0.f) lean_setpoint(sp, f.force, mass, k);
  if (gain > 0.f) {
    const float weight = mass * core::kGravity;
    float h[3];
    tilt_force(h, f.force, weight, gain);
    update_tilt_rate(tr, h, dt);
    relative_rates(tr, q, w);
    tilt_attitude_holding(q, tr.h);
  }
  return f.force;
}

// cos of the tilt (angle between body z and world z) of a unit quaternion: R22 of R_NED.
inline float cos_tilt(const float q[4]) { return 1.f - 2.f * (q[1] * q[1] + q[2] * q[2]); }

}  // namespace nnfc::neural_control
