#include "modules/mc_control/rate_control.h"

#include <math.h>

namespace nnfc::mc_control {

using core::Vec3;

Vec3 RateControl::update(const Vec3& rate, const Vec3& rate_sp, const Vec3& rate_d, float dt, const int sat[3],
                         bool integrate) {
  Vec3 err = rate_sp - rate;
  Vec3 out = err.emult(g_.p) + integral_ - rate_d.emult(g_.d);
  if (integrate) {
    for (int i = 0; i < 3; ++i) {
      float e = err[i];
      if ((sat[i] > 0 && e > 0) || (sat[i] < 0 && e < 0)) e = 0.f;  // would wind further into saturation
      // Fade the integration out for large errors (fast manoeuvres, bad tracking): 0 at 400 deg/s.
      float f = e / 6.98f;
      float fade = fmaxf(0.f, 1.f - f * f);
      float v = integral_[i] + fade * g_.i[i] * e * dt;
      if (isfinite(v)) integral_[i] = core::clamp(v, -g_.integrator_limit[i], g_.integrator_limit[i]);
    }
  }
  return out;
}

}  // namespace nnfc::mc_control
