#include "modules/mc_control/attitude_control.h"

#include <math.h>

namespace nnfc::mc_control {

using core::Quat;
using core::Vec3;

Vec3 AttitudeControl::update(const Quat& q_in, const Quat& qd_in, float yaw_rate_ff) const {
  const Quat q = q_in.normalized();
  Quat qd = qd_in.normalized();
  // Reduced attitude: the smallest rotation that brings the current thrust axis onto the desired one.
  const Vec3 e_z = q.to_dcm().col(2), e_z_d = qd.to_dcm().col(2);
  Quat qd_red = Quat::from_two_vectors(e_z, e_z_d) * q;
  // Blend in the yaw part of the full attitude by the yaw weight.
  float w = core::clamp(g_.yaw_weight, 0.f, 1.f);
  Quat q_mix = (qd_red.conjugate() * qd).canonical();
  float mw = core::clamp(q_mix.w, -1.f, 1.f), mz = core::clamp(q_mix.z, -1.f, 1.f);
  qd = qd_red * Quat{cosf(w * acosf(mw)), 0.f, 0.f, sinf(w * asinf(mz))};
  // Error in body frame; 2*imag of the canonical error quaternion ~ rotation vector for small errors.
  Quat qe = (q.conjugate() * qd).canonical();
  Vec3 eq = qe.imag() * 2.f;
  Vec3 rate_sp = eq.emult(g_.p);
  // Yaw-rate feed-forward, expressed in body axes.
  if (isfinite(yaw_rate_ff)) rate_sp += q.rotate_inverse(Vec3{0, 0, yaw_rate_ff});
  for (int i = 0; i < 3; ++i) rate_sp[i] = core::clamp(rate_sp[i], -g_.rate_max[i], g_.rate_max[i]);
  return rate_sp;
}

}  // namespace nnfc::mc_control
