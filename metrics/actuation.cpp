#include "metrics/actuation.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <unsupported/Eigen/FFT>

namespace nnfc::metrics {

double spectral_smoothness(const float* x, std::size_t n, std::size_t stride, double fs) {
  if (n < 2 || !(fs > 0)) return NAN;
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = x[k * stride];
  std::vector<std::complex<double>> spec;
  Eigen::FFT<double> fft;  // any n (mixed radix), so no zero padding distorts the spectrum
  fft.fwd(spec, v);
  double s = 0;
  for (std::size_t i = 1; i <= n / 2; ++i)
    s += std::abs(spec[i]) * (static_cast<double>(i) * fs / static_cast<double>(n));
  return 2.0 / (static_cast<double>(n) * fs) * s;
}

namespace {
std::size_t motors_of(const CommandSeries& u) { return u.empty() ? 0 : u.front().size(); }
}  // namespace

double window_std(const CommandSeries& u, const Window& w) {
  const std::size_t m = motors_of(u), n = w.size();
  if (n < 2 || m == 0 || w.last > u.size()) return NAN;
  double acc = 0;
  for (std::size_t j = 0; j < m; ++j) {
    double mean = 0;
    for (std::size_t k = w.first; k < w.last; ++k) mean += u[k][j];
    mean /= static_cast<double>(n);
    double var = 0;
    for (std::size_t k = w.first; k < w.last; ++k) var += (u[k][j] - mean) * (u[k][j] - mean);
    acc += std::sqrt(var / static_cast<double>(n));
  }
  return acc / static_cast<double>(m);
}

ActuationQuality actuation_quality(const CommandSeries& u, double rate_hz, const std::vector<Window>& holds,
                                   Window span, bool spectral) {
  ActuationQuality q;
  q.rate_hz = rate_hz;
  if (span.size() == 0) span = {0, u.size()};
  span.last = std::min(span.last, u.size());
  const std::size_t m = motors_of(u), n = span.size();
  q.samples = n;
  q.hold_std = q.hold_std_max = NAN;
  q.mean_abs_change = q.smoothness = q.saturated_fraction = q.max_abs_change = NAN;
  if (m == 0 || n < 2) return q;
  double change = 0, max_change = 0;
  for (std::size_t k = span.first + 1; k < span.last; ++k)
    for (std::size_t j = 0; j < m; ++j) {
      const double d = std::abs(u[k][j] - u[k - 1][j]);
      change += d;
      max_change = std::max(max_change, d);
    }
  q.mean_abs_change = change / (static_cast<double>(n - 1) * static_cast<double>(m));
  q.max_abs_change = max_change;
  std::size_t saturated = 0;
  for (std::size_t k = span.first; k < span.last; ++k)
    saturated +=
        std::any_of(u[k].begin(), u[k].end(), [](float c) { return c < kCommandFloor || c > kCommandCeiling; });
  q.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(n);
  if (spectral) {
    std::vector<float> flat(n * m);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j = 0; j < m; ++j) flat[k * m + j] = u[span.first + k][j];
    double sm = 0;
    for (std::size_t j = 0; j < m; ++j) sm += spectral_smoothness(flat.data() + j, n, m, rate_hz);
    q.smoothness = sm / static_cast<double>(m);
  }
  double sum = 0;
  for (const Window& w : holds) {
    const double s = window_std(u, w);
    if (std::isnan(s)) continue;
    sum += s;
    q.hold_std_max = std::isnan(q.hold_std_max) ? s : std::max(q.hold_std_max, s);
    ++q.hold_windows;
  }
  if (q.hold_windows) q.hold_std = sum / static_cast<double>(q.hold_windows);
  return q;
}

ActuationQuality average(const std::vector<ActuationQuality>& qs) {
  ActuationQuality r;
  r.hold_std = r.hold_std_max = r.mean_abs_change = r.smoothness = r.saturated_fraction = r.max_abs_change = NAN;
  double s[4] = {0, 0, 0, 0};
  int c[4] = {0, 0, 0, 0};
  auto worst = [](double& acc, double v) {
    if (!std::isnan(v)) acc = std::isnan(acc) ? v : std::max(acc, v);
  };
  for (const auto& q : qs) {
    const double v[4] = {q.hold_std, q.mean_abs_change, q.smoothness, q.saturated_fraction};
    for (int i = 0; i < 4; ++i)
      if (!std::isnan(v[i])) s[i] += v[i], ++c[i];
    worst(r.hold_std_max, q.hold_std_max);
    worst(r.max_abs_change, q.max_abs_change);
    r.samples += q.samples;
    r.hold_windows += q.hold_windows;
    r.rate_hz = q.rate_hz;
  }
  if (c[0]) r.hold_std = s[0] / c[0];
  if (c[1]) r.mean_abs_change = s[1] / c[1];
  if (c[2]) r.smoothness = s[2] / c[2];
  if (c[3]) r.saturated_fraction = s[3] / c[3];
  return r;
}

}  // namespace nnfc::metrics
