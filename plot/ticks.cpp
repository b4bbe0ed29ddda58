#include "ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nnfc::plot {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return out;
  // A larger target where the first step leaves a single tick (0.001 .. 0.701 in steps of 0.5).
  for (int t = std::max(1, target); out.size() < 2 && t <= 4 * std::max(1, target); t *= 2) {
    const double raw = (hi - lo) / t;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    // Of 1, 2, 5 and 10 times the magnitude, the step whose tick count comes closest to the target.
    double step = mag;
    for (double m : {2.0, 5.0, 10.0})
      if (std::abs((hi - lo) / (m * mag) - t) < std::abs((hi - lo) / step - t)) step = m * mag;
    const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
    out.clear();
    // Multiples of the step (not sums), so 0.6 comes out as 6 * 0.1 and 0 as exactly 0.
    for (double k = first; k <= last; ++k) out.push_back(k * step);
  }
  return out;
}

namespace {
// The fewest decimals (up to 12) that show `step` exactly.
int decimals_for(double step) {
  step = std::abs(step);
  for (int d = 0; d < 12; ++d) {
    const double s = step * std::pow(10.0, d), r = std::round(s);
    if (r >= 1 && std::abs(s - r) < 1e-6 * s) return d;
  }
  return 12;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);  // no "-0.0"
  return s;
}
}  // namespace

std::vector<std::string> tick_labels(const std::vector<double>& ticks) {
  std::vector<std::string> out;
  if (ticks.empty()) return out;
  double step = 0, maxabs = 0;
  for (size_t i = 0; i < ticks.size(); ++i) {
    maxabs = std::max(maxabs, std::abs(ticks[i]));
    if (i) step = std::max(step, ticks[i] - ticks[i - 1]);
  }
  if (step <= 0) step = maxabs > 0 ? maxabs : 1;
  const auto zero = [&](double v) { return std::abs(v) < step * 1e-6; };
  if (maxabs >= 1e4 && maxabs < 1e15) {
    // SI: the suffix the biggest tick reaches, for every tick ("0.5M, 1.0M, 1.5M"); plain numbers where
    // that would need more than two decimals (a narrow range around a large value: 1000000.1, 1000000.2).
    static constexpr const char* kSuffix[] = {"", "k", "M", "G", "T"};
    const int e3 = std::clamp(static_cast<int>(std::floor(std::log10(maxabs) / 3 + 1e-9)), 1, 4);
    const double scale = std::pow(1000.0, e3);
    const int d = decimals_for(step / scale);
    if (d <= 2) {
      for (double v : ticks) out.push_back(zero(v) ? "0" : fixed(v / scale, d) + kSuffix[e3]);
      return out;
    }
  }
  if (maxabs > 0 && (maxabs < 1e-3 || maxabs >= 1e15)) {
    const int e = static_cast<int>(std::floor(std::log10(maxabs) + 1e-9));
    const double scale = std::pow(10.0, e);
    const int d = decimals_for(step / scale);
    for (double v : ticks) out.push_back(zero(v) ? "0" : fixed(v / scale, d) + "e" + std::to_string(e));
    return out;
  }
  const int d = decimals_for(step);
  for (double v : ticks) out.push_back(fixed(zero(v) ? 0.0 : v, d));
  return out;
}

}  // namespace nnfc::plot
