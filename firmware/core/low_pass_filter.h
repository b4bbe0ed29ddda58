// Second-order Butterworth low-pass (biquad, direct form II) for gyro and derivative filtering.
// cutoff <= 0 or >= Nyquist: pass-through.
#pragma once
#include <math.h>

#include "core/math.h"

namespace nnfc::core {

class LowPassFilter2 {
 public:
  void set_cutoff(float sample_hz, float cutoff_hz) {
    if (!(cutoff_hz > 0.f) || !(sample_hz > 0.f) || cutoff_hz >= 0.5f * sample_hz) {
      pass_ = true;
      return;
    }
    pass_ = false;
    const float fr = sample_hz / cutoff_hz;
    const float ohm = tanf(kPi / fr);
    const float c = 1.f + 2.f * cosf(kPi / 4.f) * ohm + ohm * ohm;
    b0_ = ohm * ohm / c;
    b1_ = 2.f * b0_;
    b2_ = b0_;
    a1_ = 2.f * (ohm * ohm - 1.f) / c;
    a2_ = (1.f - 2.f * cosf(kPi / 4.f) * ohm + ohm * ohm) / c;
  }
  float apply(float x) {
    if (pass_) return x;
    float d0 = x - d1_ * a1_ - d2_ * a2_;
    if (!isfinite(d0)) d0 = x;  // recover from a bad sample
    float y = d0 * b0_ + d1_ * b1_ + d2_ * b2_;
    d2_ = d1_;
    d1_ = d0;
    return y;
  }
  // Start in steady state at x (no transient from zero).
  void reset(float x) {
    if (pass_) return;
    d1_ = d2_ = x / (1.f + a1_ + a2_);
  }

 private:
  bool pass_ = true;
  float b0_ = 1, b1_ = 0, b2_ = 0, a1_ = 0, a2_ = 0;
  float d1_ = 0, d2_ = 0;
};

}  // namespace nnfc::core
