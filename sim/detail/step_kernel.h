// The per-vehicle step, written once for a lane of a structure-of-arrays block and compiled with
// `omp simd` so that each SIMD lane runs exactly the scalar arithmetic (no FMA contraction, no fast-math:
// bitwise the same whatever the vector width, lane or block). Included by the kernel translation units.
#pragma once
#include <cmath>

#include "sim/detail/kernel_types.h"

namespace nnfc::sim::detail {

template <typename T>
struct Rigid {
  T p[3], v[3], q[4], w[3];
};

// Body wrench of the motors from their thrusts.
template <typename T, int M>
inline void motor_wrench(const KernelConstants<T>& c, const T* thrust, T* f, T* tau) {
  f[0] = f[1] = f[2] = tau[0] = tau[1] = tau[2] = T(0);
  for (int j = 0; j < M; ++j)
    for (int a = 0; a < 3; ++a) {
      f[a] = f[a] + c.force_coef[j][a] * thrust[j];
      tau[a] = tau[a] + c.torque_coef[j][a] * thrust[j];
    }
}

// Rotate v by q (conj = false: body -> world) or by its inverse (conj = true).
template <typename T>
inline void rotate(const T* q, const T* v, T* out, bool conj) {
  const T s = conj ? -T(1) : T(1);
  const T x = s * q[1], y = s * q[2], z = s * q[3], w = q[0];
  const T tx = T(2) * (y * v[2] - z * v[1]);
  const T ty = T(2) * (z * v[0] - x * v[2]);
  const T tz = T(2) * (x * v[1] - y * v[0]);
  out[0] = v[0] + w * tx + (y * tz - z * ty);
  out[1] = v[1] + w * ty + (z * tx - x * tz);
  out[2] = v[2] + w * tz + (x * ty - y * tx);
}

// Per-lane parameters read once per step.
template <typename T>
struct LaneParams {
  T inv_mass;
  T I[6], Ii[6];
  T fext[3], text[3];
};

// Time derivative of the rigid body given the motors' body wrench.
template <typename T>
inline void derivative(const KernelConstants<T>& c, const LaneParams<T>& lp, const Rigid<T>& s, const T* fb, const T* tb, Rigid<T>& d) {
  // Drag in body axes.
  T vb[3];
  rotate(s.q, s.v, vb, true);
  T f[3];
  for (int a = 0; a < 3; ++a) f[a] = fb[a] - (c.drag_linear[a] * vb[a] + c.drag_quadratic[a] * vb[a] * std::fabs(vb[a]));
  T fw[3];
  rotate(s.q, f, fw, false);
  for (int a = 0; a < 3; ++a) {
    d.p[a] = s.v[a];
    d.v[a] = (fw[a] + lp.fext[a]) * lp.inv_mass;
  }
  d.v[2] = d.v[2] + c.gravity;
  // q' = 1/2 q (x) (0, w)
  const T h = T(0.5);
  d.q[0] = -h * (s.q[1] * s.w[0] + s.q[2] * s.w[1] + s.q[3] * s.w[2]);
  d.q[1] = h * (s.q[0] * s.w[0] + s.q[2] * s.w[2] - s.q[3] * s.w[1]);
  d.q[2] = h * (s.q[0] * s.w[1] - s.q[1] * s.w[2] + s.q[3] * s.w[0]);
  d.q[3] = h * (s.q[0] * s.w[2] + s.q[1] * s.w[1] - s.q[2] * s.w[0]);
  // w' = I^-1 (tau - w x I w)
  const T* I = lp.I;
  const T Iw0 = I[0] * s.w[0] + I[3] * s.w[1] + I[4] * s.w[2];
  const T Iw1 = I[3] * s.w[0] + I[1] * s.w[1] + I[5] * s.w[2];
  const T Iw2 = I[4] * s.w[0] + I[5] * s.w[1] + I[2] * s.w[2];
  const T r0 = tb[0] + lp.text[0] - c.drag_angular[0] * s.w[0] - (s.w[1] * Iw2 - s.w[2] * Iw1);
  const T r1 = tb[1] + lp.text[1] - c.drag_angular[1] * s.w[1] - (s.w[2] * Iw0 - s.w[0] * Iw2);
  const T r2 = tb[2] + lp.text[2] - c.drag_angular[2] * s.w[2] - (s.w[0] * Iw1 - s.w[1] * Iw0);
  const T* J = lp.Ii;
  d.w[0] = J[0] * r0 + J[3] * r1 + J[4] * r2;
  d.w[1] = J[3] * r0 + J[1] * r1 + J[5] * r2;
  d.w[2] = J[4] * r0 + J[5] * r1 + J[2] * r2;
}

template <typename T>
inline void axpy(const Rigid<T>& s, T h, const Rigid<T>& d, Rigid<T>& out) {
  for (int a = 0; a < 3; ++a) {
    out.p[a] = s.p[a] + h * d.p[a];
    out.v[a] = s.v[a] + h * d.v[a];
    out.w[a] = s.w[a] + h * d.w[a];
  }
  for (int a = 0; a < 4; ++a) out.q[a] = s.q[a] + h * d.q[a];
}

// One step of lane l. RK4: the rotor speeds follow their exact exponential lag inside the step, so the
// thrust at the stages is taken at t, t + dt/2 and t + dt. Semi-implicit Euler: rotors first, then
// velocities with the new thrust, then positions/attitude with the new velocities.
template <typename T, int M, bool kRk4>
inline void step_lane(const KernelConstants<T>& c, const KernelLanes<T>& L, int l) {
  LaneParams<T> lp;
  lp.inv_mass = L.inv_mass[l];
  for (int a = 0; a < 6; ++a) {
    lp.I[a] = L.inertia[a][l];
    lp.Ii[a] = L.inv_inertia[a][l];
  }
  for (int a = 0; a < 3; ++a) {
    lp.fext[a] = L.force_ext[a][l];
    lp.text[a] = L.torque_ext[a][l];
  }
  Rigid<T> s0;
  for (int a = 0; a < 3; ++a) {
    s0.p[a] = L.state[a][l];
    s0.v[a] = L.state[3 + a][l];
    s0.w[a] = L.state[10 + a][l];
  }
  for (int a = 0; a < 4; ++a) s0.q[a] = L.state[6 + a][l];

  // Rotor speeds: exact first-order lag toward the command; the up or down constant by the sign of the error.
  T th0[M], thh[M], th1[M];
  for (int j = 0; j < M; ++j) {
    const T w0 = L.rotor[j][l];
    const T err = L.rotor_cmd[j][l] - w0;
    const bool up = err > T(0);
    const T a_half = up ? L.lag_up_half[j][l] : L.lag_down_half[j][l];
    const T a_full = up ? L.lag_up_full[j][l] : L.lag_down_full[j][l];
    const T wh = w0 + a_half * err;
    const T w1 = w0 + a_full * err;
    const T k = L.k_thrust[j][l];
    th0[j] = k * w0 * w0;
    thh[j] = k * wh * wh;
    th1[j] = k * w1 * w1;
    L.rotor[j][l] = w1;
  }
  const T dt = c.dt;
  Rigid<T> s1;
  if constexpr (kRk4) {
    T f0[3], t0[3], fh[3], tq[3], f1[3], t1[3];
    motor_wrench<T, M>(c, th0, f0, t0);
    motor_wrench<T, M>(c, thh, fh, tq);
    motor_wrench<T, M>(c, th1, f1, t1);
    Rigid<T> k1, k2, k3, k4, tmp;
    derivative(c, lp, s0, f0, t0, k1);
    axpy(s0, T(0.5) * dt, k1, tmp);
    derivative(c, lp, tmp, fh, tq, k2);
    axpy(s0, T(0.5) * dt, k2, tmp);
    derivative(c, lp, tmp, fh, tq, k3);
    axpy(s0, dt, k3, tmp);
    derivative(c, lp, tmp, f1, t1, k4);
    const T w6 = dt / T(6);
    for (int a = 0; a < 3; ++a) {
      s1.p[a] = s0.p[a] + w6 * (k1.p[a] + T(2) * (k2.p[a] + k3.p[a]) + k4.p[a]);
      s1.v[a] = s0.v[a] + w6 * (k1.v[a] + T(2) * (k2.v[a] + k3.v[a]) + k4.v[a]);
      s1.w[a] = s0.w[a] + w6 * (k1.w[a] + T(2) * (k2.w[a] + k3.w[a]) + k4.w[a]);
    }
    for (int a = 0; a < 4; ++a) s1.q[a] = s0.q[a] + w6 * (k1.q[a] + T(2) * (k2.q[a] + k3.q[a]) + k4.q[a]);
  } else {
    T f1[3], t1[3];
    motor_wrench<T, M>(c, th1, f1, t1);
    Rigid<T> d;
    derivative(c, lp, s0, f1, t1, d);
    for (int a = 0; a < 3; ++a) {
      s1.v[a] = s0.v[a] + dt * d.v[a];
      s1.w[a] = s0.w[a] + dt * d.w[a];
      s1.p[a] = s0.p[a] + dt * s1.v[a];
    }
    Rigid<T> mid = s0;
    for (int a = 0; a < 3; ++a) mid.w[a] = s1.w[a];
    derivative(c, lp, mid, f1, t1, d);  // only d.q is used: attitude moves with the new rates
    for (int a = 0; a < 4; ++a) s1.q[a] = s0.q[a] + dt * d.q[a];
  }
  const T qn = T(1) / std::sqrt(s1.q[0] * s1.q[0] + s1.q[1] * s1.q[1] + s1.q[2] * s1.q[2] + s1.q[3] * s1.q[3]);
  for (int a = 0; a < 4; ++a) s1.q[a] = s1.q[a] * qn;

  // Ground contact (NED: below ground is z > ground_z): rest on it, no sinking and no bounce; the
  // vehicle sticks (no sliding or rotation) until the motors lift it off.
  const bool contact = c.ground && s1.p[2] >= c.ground_z;
  const bool was_on_ground = L.on_ground[l] > T(0);
  const bool touchdown = contact && !was_on_ground;
  const T speed_sq = s1.v[0] * s1.v[0] + s1.v[1] * s1.v[1] + s1.v[2] * s1.v[2];
  const T cos_tilt = T(1) - T(2) * (s1.q[1] * s1.q[1] + s1.q[2] * s1.q[2]);
  const bool crash = touchdown && (speed_sq > c.crash_speed_sq || cos_tilt < c.cos_crash_tilt);
  s1.p[2] = contact ? c.ground_z : s1.p[2];
  for (int a = 0; a < 3; ++a) {
    s1.v[a] = contact ? T(0) : s1.v[a];
    s1.w[a] = contact ? T(0) : s1.w[a];
  }
  L.on_ground[l] = contact ? T(1) : T(0);
  L.touchdown[l] = touchdown ? T(1) : T(0);
  L.crashed[l] = (crash || L.crashed[l] > T(0)) ? T(1) : T(0);

  const T inv_dt = T(1) / dt;
  for (int a = 0; a < 3; ++a) {
    L.accel[a][l] = (s1.v[a] - s0.v[a]) * inv_dt;
    L.state[a][l] = s1.p[a];
    L.state[3 + a][l] = s1.v[a];
    L.state[10 + a][l] = s1.w[a];
  }
  for (int a = 0; a < 4; ++a) L.state[6 + a][l] = s1.q[a];
}

template <typename T, int M, bool kRk4, int B>
inline void step_block(const KernelConstants<T>& c, const KernelLanes<T>& L) {
#pragma omp simd
  for (int l = 0; l < B; ++l) step_lane<T, M, kRk4>(c, L, l);
}

}  // namespace nnfc::sim::detail
