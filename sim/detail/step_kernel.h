// The per-vehicle step for one block of kKernelBlock vehicles, written with GCC/Clang vector extensions:
// every operation is element-wise IEEE arithmetic on a whole block (no FMA contraction, no fast-math),
// so each vehicle gets bitwise the same numbers whatever its lane, block, thread or instruction set.
// The compiler lowers the 16-wide vectors to AVX-512, AVX2 or SSE2 per translation unit.
#pragma once
#include <cmath>
#include <cstring>

#include "sim/detail/kernel_types.h"

namespace nnfc::sim::detail {

inline constexpr int kLanes = 16;  // = kKernelBlock: vehicles per block, stepped W at a time

// W-lane vectors of T (W = the instruction set's register width: wider ones lower badly).
template <typename T, int W>
struct VecOf;
template <int W>
struct VecOf<float, W> {
  typedef float V __attribute__((vector_size(sizeof(float) * W)));
  typedef int I __attribute__((vector_size(sizeof(float) * W)));
};
template <int W>
struct VecOf<double, W> {
  typedef double V __attribute__((vector_size(sizeof(double) * W)));
  typedef long long I __attribute__((vector_size(sizeof(double) * W)));
};
template <typename V>
inline constexpr int kWidth = static_cast<int>(sizeof(V) / sizeof(V{}[0]));

#define NNFC_INLINE inline __attribute__((always_inline))

template <typename V>
NNFC_INLINE V load(const void* p) {
  V v;
  std::memcpy(&v, p, sizeof(V));
  return v;
}
template <typename V>
NNFC_INLINE void store(void* p, const V& v) {
  std::memcpy(p, &v, sizeof(V));
}
// m ? a : b per lane (m: all-ones / all-zeros lanes from a comparison).
template <typename V, typename I>
NNFC_INLINE V select(I m, V a, V b) {
  return (V)((m & (I)a) | (~m & (I)b));
}
template <typename V, typename T>
NNFC_INLINE V splat(T x) {
  V v = {};
  return v + x;
}
template <typename V>
NNFC_INLINE V vsqrt(V x) {
  V r;
  for (int i = 0; i < kWidth<V>; ++i) r[i] = std::sqrt(x[i]);
  return r;
}

template <typename V>
struct Rigid {
  V p[3], v[3], q[4], w[3];
};

template <typename V>
struct LaneParams {
  V inv_mass;
  V I[6], Ii[6];
  V fext[3], text[3];
};

// Rotate v by q (body -> world), or by its inverse when s = -1.
template <typename V, typename T>
NNFC_INLINE void rotate(const V* q, const V* v, V* out, T s) {
  const V x = s * q[1], y = s * q[2], z = s * q[3], w = q[0];
  const V tx = T(2) * (y * v[2] - z * v[1]);
  const V ty = T(2) * (z * v[0] - x * v[2]);
  const V tz = T(2) * (x * v[1] - y * v[0]);
  out[0] = v[0] + w * tx + (y * tz - z * ty);
  out[1] = v[1] + w * ty + (z * tx - x * tz);
  out[2] = v[2] + w * tz + (x * ty - y * tx);
}

template <typename T, typename V, int M>
NNFC_INLINE void motor_wrench(const KernelConstants<T>& c, const V* thrust, V* f, V* tau) {
  for (int a = 0; a < 3; ++a) {
    f[a] = c.force_coef[0][a] * thrust[0];
    tau[a] = c.torque_coef[0][a] * thrust[0];
  }
  for (int j = 1; j < M; ++j)
    for (int a = 0; a < 3; ++a) {
      f[a] = f[a] + c.force_coef[j][a] * thrust[j];
      tau[a] = tau[a] + c.torque_coef[j][a] * thrust[j];
    }
}

// Time derivative of the rigid body given the motors' body wrench (fb, tb).
template <typename T, typename V>
NNFC_INLINE void derivative(const KernelConstants<T>& c, const LaneParams<V>& lp, const Rigid<V>& s, const V* fb,
                            const V* tb, Rigid<V>& d) {
  using I = typename VecOf<T, kWidth<V>>::I;
  V vb[3];
  rotate(s.q, s.v, vb, T(-1));
  V f[3];
  for (int a = 0; a < 3; ++a) {
    const V abs_vb = select((I)(vb[a] < T(0)), -vb[a], vb[a]);
    f[a] = fb[a] - (c.drag_linear[a] * vb[a] + c.drag_quadratic[a] * vb[a] * abs_vb);
  }
  V fw[3];
  rotate(s.q, f, fw, T(1));
  for (int a = 0; a < 3; ++a) {
    d.p[a] = s.v[a];
    d.v[a] = (fw[a] + lp.fext[a]) * lp.inv_mass;
  }
  d.v[2] = d.v[2] + c.gravity;
  const T h = T(0.5);  // q' = 1/2 q (x) (0, w)
  d.q[0] = -h * (s.q[1] * s.w[0] + s.q[2] * s.w[1] + s.q[3] * s.w[2]);
  d.q[1] = h * (s.q[0] * s.w[0] + s.q[2] * s.w[2] - s.q[3] * s.w[1]);
  d.q[2] = h * (s.q[0] * s.w[1] - s.q[1] * s.w[2] + s.q[3] * s.w[0]);
  d.q[3] = h * (s.q[0] * s.w[2] + s.q[1] * s.w[1] - s.q[2] * s.w[0]);
  const V* In = lp.I;  // w' = I^-1 (tau - w x I w)
  const V Iw0 = In[0] * s.w[0] + In[3] * s.w[1] + In[4] * s.w[2];
  const V Iw1 = In[3] * s.w[0] + In[1] * s.w[1] + In[5] * s.w[2];
  const V Iw2 = In[4] * s.w[0] + In[5] * s.w[1] + In[2] * s.w[2];
  const V r0 = tb[0] + lp.text[0] - c.drag_angular[0] * s.w[0] - (s.w[1] * Iw2 - s.w[2] * Iw1);
  const V r1 = tb[1] + lp.text[1] - c.drag_angular[1] * s.w[1] - (s.w[2] * Iw0 - s.w[0] * Iw2);
  const V r2 = tb[2] + lp.text[2] - c.drag_angular[2] * s.w[2] - (s.w[0] * Iw1 - s.w[1] * Iw0);
  const V* J = lp.Ii;
  d.w[0] = J[0] * r0 + J[3] * r1 + J[4] * r2;
  d.w[1] = J[3] * r0 + J[1] * r1 + J[5] * r2;
  d.w[2] = J[4] * r0 + J[5] * r1 + J[2] * r2;
}

template <typename V, typename T>
NNFC_INLINE void axpy(const Rigid<V>& s, T h, const Rigid<V>& d, Rigid<V>& out) {
  for (int a = 0; a < 3; ++a) {
    out.p[a] = s.p[a] + h * d.p[a];
    out.v[a] = s.v[a] + h * d.v[a];
    out.w[a] = s.w[a] + h * d.w[a];
  }
  for (int a = 0; a < 4; ++a) out.q[a] = s.q[a] + h * d.q[a];
}

// One step of a block. RK4: the rotor speeds follow their exact exponential lag inside the step, so the
// thrust at the stages is taken at t, t + dt/2 and t + dt. Semi-implicit Euler: rotors first, then
// velocities with the new thrust, then positions and attitude with the new velocities and rates.
template <typename T, int W, int M, bool kRk4>
NNFC_INLINE void step_lanes(const KernelConstants<T>& c, const KernelLanes<T>& L, int o) {
  using V = typename VecOf<T, W>::V;
  using I = typename VecOf<T, W>::I;
  LaneParams<V> lp;
  lp.inv_mass = load<V>(L.inv_mass + o);
  for (int a = 0; a < 6; ++a) {
    lp.I[a] = load<V>(L.inertia[a] + o);
    lp.Ii[a] = load<V>(L.inv_inertia[a] + o);
  }
  for (int a = 0; a < 3; ++a) {
    lp.fext[a] = load<V>(L.force_ext[a] + o);
    lp.text[a] = load<V>(L.torque_ext[a] + o);
  }
  Rigid<V> s0;
  for (int a = 0; a < 3; ++a) {
    s0.p[a] = load<V>(L.state[a] + o);
    s0.v[a] = load<V>(L.state[3 + a] + o);
    s0.w[a] = load<V>(L.state[10 + a] + o);
  }
  for (int a = 0; a < 4; ++a) s0.q[a] = load<V>(L.state[6 + a] + o);

  // Rotor speeds: exact first-order lag toward the command; the up or down constant by the sign of the error.
  V th0[M], thh[M], th1[M];
  for (int j = 0; j < M; ++j) {
    const V w0 = load<V>(L.rotor[j] + o);
    const V err = load<V>(L.rotor_cmd[j] + o) - w0;
    const I up = (I)(err > T(0));
    const V a_half = select(up, load<V>(L.lag_up_half[j] + o), load<V>(L.lag_down_half[j] + o));
    const V a_full = select(up, load<V>(L.lag_up_full[j] + o), load<V>(L.lag_down_full[j] + o));
    const V wh = w0 + a_half * err;
    const V w1 = w0 + a_full * err;
    const V k = load<V>(L.k_thrust[j] + o);
    th0[j] = k * w0 * w0;
    thh[j] = k * wh * wh;
    th1[j] = k * w1 * w1;
    store(L.rotor[j] + o, w1);
  }
  const T dt = c.dt;
  Rigid<V> s1;
  if constexpr (kRk4) {
    V f0[3], t0[3], fh[3], tq[3], f1[3], t1[3];
    motor_wrench<T, V, M>(c, th0, f0, t0);
    motor_wrench<T, V, M>(c, thh, fh, tq);
    motor_wrench<T, V, M>(c, th1, f1, t1);
    Rigid<V> k1, k2, k3, k4, tmp;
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
    V f1[3], t1[3];
    motor_wrench<T, V, M>(c, th1, f1, t1);
    Rigid<V> d;
    derivative(c, lp, s0, f1, t1, d);
    for (int a = 0; a < 3; ++a) {
      s1.v[a] = s0.v[a] + dt * d.v[a];
      s1.w[a] = s0.w[a] + dt * d.w[a];
      s1.p[a] = s0.p[a] + dt * s1.v[a];
    }
    const T h = T(0.5);  // attitude moves with the new rates
    const V* q = s0.q;
    const V* w = s1.w;
    s1.q[0] = q[0] + dt * (-h * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]));
    s1.q[1] = q[1] + dt * (h * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]));
    s1.q[2] = q[2] + dt * (h * (q[0] * w[1] - q[1] * w[2] + q[3] * w[0]));
    s1.q[3] = q[3] + dt * (h * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]));
  }
  const V qn = T(1) / vsqrt(s1.q[0] * s1.q[0] + s1.q[1] * s1.q[1] + s1.q[2] * s1.q[2] + s1.q[3] * s1.q[3]);
  for (int a = 0; a < 4; ++a) s1.q[a] = s1.q[a] * qn;

  // Ground contact (NED: below ground is z > ground_z): rest on it, no sinking and no bounce; the
  // vehicle sticks (no sliding or rotation) until the motors lift it off.
  const V zero = splat<V>(T(0)), one = splat<V>(T(1));
  const I ground = (I)(splat<V>(c.ground ? T(1) : T(0)) > T(0));
  const I contact = ground & (I)(s1.p[2] >= c.ground_z);
  const I was_on_ground = (I)(load<V>(L.on_ground + o) > T(0));
  const I touchdown = contact & ~was_on_ground;
  const V speed_sq = s1.v[0] * s1.v[0] + s1.v[1] * s1.v[1] + s1.v[2] * s1.v[2];
  const V cos_tilt = T(1) - T(2) * (s1.q[1] * s1.q[1] + s1.q[2] * s1.q[2]);
  const I crash = touchdown & ((I)(speed_sq > c.crash_speed_sq) | (I)(cos_tilt < c.cos_crash_tilt));
  s1.p[2] = select(contact, splat<V>(c.ground_z), s1.p[2]);
  for (int a = 0; a < 3; ++a) {
    s1.v[a] = select(contact, zero, s1.v[a]);
    s1.w[a] = select(contact, zero, s1.w[a]);
  }
  store(L.on_ground + o, select(contact, one, zero));
  store(L.touchdown + o, select(touchdown, one, zero));
  store(L.crashed + o, select(crash | (I)(load<V>(L.crashed + o) > T(0)), one, zero));

  const T inv_dt = T(1) / dt;
  for (int a = 0; a < 3; ++a) {
    store(L.accel[a] + o, (s1.v[a] - s0.v[a]) * inv_dt);
    store(L.state[a] + o, s1.p[a]);
    store(L.state[3 + a] + o, s1.v[a]);
    store(L.state[10 + a] + o, s1.w[a]);
  }
  for (int a = 0; a < 4; ++a) store(L.state[6 + a] + o, s1.q[a]);
}

// A block of kLanes vehicles, W at a time.
template <typename T, int W, int M, bool kRk4>
inline void step_block(const KernelConstants<T>& c, const KernelLanes<T>& L) {
  static_assert(kLanes % W == 0);
  for (int o = 0; o < kLanes; o += W) step_lanes<T, W, M, kRk4>(c, L, o);
}

#undef NNFC_INLINE

}  // namespace nnfc::sim::detail
