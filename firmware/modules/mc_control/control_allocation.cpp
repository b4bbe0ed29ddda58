#include "modules/mc_control/control_allocation.h"

#include <math.h>

#include "core/thrust_curve.h"

namespace nnfc::mc_control {

using core::Vec3;

namespace {
// In-place inverse of a 4x4 matrix by Gauss-Jordan with partial pivoting; false when singular.
bool invert4(float a[4][4], float inv[4][4]) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) inv[i][j] = i == j ? 1.f : 0.f;
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int r = c + 1; r < 4; ++r)
      if (fabsf(a[r][c]) > fabsf(a[p][c])) p = r;
    if (fabsf(a[p][c]) < 1e-9f) return false;
    for (int j = 0; j < 4; ++j) {
      float t = a[c][j];
      a[c][j] = a[p][j];
      a[p][j] = t;
      t = inv[c][j];
      inv[c][j] = inv[p][j];
      inv[p][j] = t;
    }
    float d = 1.f / a[c][c];
    for (int j = 0; j < 4; ++j) {
      a[c][j] *= d;
      inv[c][j] *= d;
    }
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      float f = a[r][c];
      for (int j = 0; j < 4; ++j) {
        a[r][j] -= f * a[c][j];
        inv[r][j] -= f * inv[c][j];
      }
    }
  }
  return true;
}
}  // namespace

bool ControlAllocation::configure(const core::Airframe& af) {
  n_ = 0;
  if (af.num_motors < 4 || af.num_motors > core::Airframe::kMaxMotors) return false;
  const int n = af.num_motors;
  max_total_ = 0;
  for (int j = 0; j < n; ++j) {
    const auto& m = af.motors[j];
    Vec3 p = Vec3::from(m.position), a = Vec3::from(m.axis).normalized();
    Vec3 tau = p.cross(a) - a * m.km;
    b_[0][j] = tau.x;
    b_[1][j] = tau.y;
    b_[2][j] = tau.z;
    b_[3][j] = -a.z;  // thrust counted positive upward (along -z body)
    max_[j] = m.max_thrust;
    max_total_ += m.max_thrust * (-a.z);
  }
  // B+ = B^T (B B^T)^-1
  float bbt[4][4], inv[4][4];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      float s = 0;
      for (int j = 0; j < n; ++j) s += b_[r][j] * b_[c][j];
      bbt[r][c] = s;
    }
  if (!invert4(bbt, inv)) return false;
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 4; ++c) {
      float s = 0;
      for (int r = 0; r < 4; ++r) s += b_[r][j] * inv[r][c];
      m_[j][c] = s;
    }
  n_ = n;
  return true;
}

// Moves u along `direction` by the gain that best fits every motor into [0, max]: the gains that would
// bring each violating motor exactly to its bound are collected, the extreme ones on each side summed
// (so a saturation on one side only is removed fully, saturations on both sides balanced), then the
// same once more at half weight to split what is left between the two sides. Gain clamped to [lo, hi].
void ControlAllocation::desaturate(float* u, const float* d, float lo_gain, float hi_gain) const {
  auto gain = [&](const float* v) {
    float kmin = 0, kmax = 0;
    for (int j = 0; j < n_; ++j) {
      if (fabsf(d[j]) < 1e-9f) continue;
      float k = 0;
      if (v[j] < 0.f)
        k = -v[j] / d[j];
      else if (v[j] > max_[j])
        k = (max_[j] - v[j]) / d[j];
      else
        continue;
      kmin = k < kmin ? k : kmin;
      kmax = k > kmax ? k : kmax;
    }
    return kmin + kmax;
  };
  float k = core::clamp(gain(u), lo_gain, hi_gain);
  for (int j = 0; j < n_; ++j) u[j] += k * d[j];
  float k2 = core::clamp(0.5f * gain(u), lo_gain - k, hi_gain - k);
  for (int j = 0; j < n_; ++j) u[j] += k2 * d[j];
}

AllocationResult ControlAllocation::allocate(const Vec3& torque, float thrust, float fac) const {
  AllocationResult r;
  if (n_ == 0) return r;
  constexpr int N = core::Airframe::kMaxMotors;
  float u[N] = {}, d_thr[N] = {}, d_roll[N] = {}, d_pitch[N] = {}, d_yaw[N] = {};
  for (int j = 0; j < n_; ++j) {
    d_roll[j] = m_[j][0] * torque.x;
    d_pitch[j] = m_[j][1] * torque.y;
    d_yaw[j] = m_[j][2] * torque.z;
    d_thr[j] = m_[j][3];
    u[j] = d_roll[j] + d_pitch[j] + m_[j][3] * thrust;
  }
  // 1. Roll, pitch and thrust; shift the collective (in newtons, unbounded) to fit, then reduce roll and
  //    pitch (gain in [-1, 0]: never reversed) only if shifting could not fit them.
  desaturate(u, d_thr, -1e9f, 1e9f);
  desaturate(u, d_roll, -1.f, 0.f);
  desaturate(u, d_pitch, -1.f, 0.f);
  // 2. Yaw on top, reduced (never reversed) until it fits; then let the collective absorb the rest.
  for (int j = 0; j < n_; ++j) u[j] += d_yaw[j];
  desaturate(u, d_yaw, -1.f, 0.f);
  desaturate(u, d_thr, -1e9f, 1e9f);

  Vec3 tau;
  float thr = 0;
  for (int j = 0; j < n_; ++j) {
    u[j] = core::clamp(u[j], 0.f, max_[j]);
    r.thrust[j] = u[j];
    r.command[j] = core::thrust_fraction_to_command(u[j] / max_[j], fac);
    tau.x += b_[0][j] * u[j];
    tau.y += b_[1][j] * u[j];
    tau.z += b_[2][j] * u[j];
    thr += b_[3][j] * u[j];
  }
  r.torque_achieved = tau;
  r.thrust_achieved = thr;
  for (int i = 0; i < 3; ++i) {
    float want = torque[i], got = tau[i];
    float tol = 1e-4f + 1e-3f * fabsf(want);
    if (want > 0 && got < want - tol)
      r.saturation[i] = 1;
    else if (want < 0 && got > want + tol)
      r.saturation[i] = -1;
  }
  return r;
}

}  // namespace nnfc::mc_control
