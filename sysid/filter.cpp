#include "sysid/filter.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace nnfc::sysid {
namespace {

struct Biquad {
  double b0, b1, b2, a1, a2;
};

// Bilinear-transform Butterworth, Q = 1/sqrt(2).
Biquad butterworth(double fc, double fs) {
  fc = std::min(fc, 0.45 * fs);
  const double k = std::tan(std::numbers::pi * fc / fs);
  const double q = std::numbers::sqrt2 / 2;
  const double norm = 1.0 / (1.0 + k / q + k * k);
  Biquad f;
  f.b0 = k * k * norm;
  f.b1 = 2 * f.b0;
  f.b2 = f.b0;
  f.a1 = 2 * (k * k - 1) * norm;
  f.a2 = (1 - k / q + k * k) * norm;
  return f;
}

// One pass, started at steady state on the first sample (no start-up transient).
void run(const Biquad& f, std::vector<double>& x) {
  if (x.empty()) return;
  const double x0 = x.front();
  double x1 = x0, x2 = x0, y1 = x0, y2 = x0;
  for (double& v : x) {
    const double y = f.b0 * v + f.b1 * x1 + f.b2 * x2 - f.a1 * y1 - f.a2 * y2;
    x2 = x1, x1 = v, y2 = y1, y1 = y;
    v = y;
  }
}

}  // namespace

std::vector<double> filtfilt_lowpass(const std::vector<double>& x, double cutoff_hz, double rate_hz) {
  const Biquad f = butterworth(cutoff_hz, rate_hz);
  std::vector<double> y = x;
  run(f, y);
  std::reverse(y.begin(), y.end());
  run(f, y);
  std::reverse(y.begin(), y.end());
  return y;
}

std::vector<double> derivative(const std::vector<double>& x, double dt) {
  const size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  d[0] = (x[1] - x[0]) / dt;
  d[n - 1] = (x[n - 1] - x[n - 2]) / dt;
  for (size_t i = 1; i + 1 < n; ++i) d[i] = (x[i + 1] - x[i - 1]) / (2 * dt);
  return d;
}

}  // namespace nnfc::sysid
