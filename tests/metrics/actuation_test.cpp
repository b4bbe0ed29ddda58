// Actuation-quality figures against values worked out by hand from their definitions.
#include <gtest/gtest.h>

#include <cmath>

#include "metrics/actuation.h"

namespace nnfc::metrics {
namespace {

CommandSeries sine(int n, double fs, double amp, double f, double offset, int motors = 4) {
  CommandSeries u(static_cast<size_t>(n), std::vector<float>(static_cast<size_t>(motors)));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < motors; ++j) u[k][j] = static_cast<float>(offset + amp * std::sin(2 * M_PI * f * k / fs));
  return u;
}

TEST(Actuation, SpectralSmoothnessOfASineIsAmplitudeTimesFrequencyOverRate) {
  // A whole number of periods: one DFT bin of magnitude A n / 2 at f, so Sm = 2/(n fs) * (A n / 2) f = A f / fs.
  const double fs = 650, f = 13, amp = 0.2;
  const int n = 1300;  // 2 s: 26 periods
  auto flat = [](const CommandSeries& u) {
    std::vector<float> x;
    for (const auto& r : u) x.push_back(r[0]);
    return x;
  };
  const auto u = flat(sine(n, fs, amp, f, 0.5, 1));
  EXPECT_NEAR(spectral_smoothness(u.data(), u.size(), 1, fs), amp * f / fs, 1e-6);
  // n not a power of two (20 periods of 50 samples), as a 650 Hz window usually is not.
  const auto v = flat(sine(1000, fs, amp, f, 0.5, 1));
  EXPECT_NEAR(spectral_smoothness(v.data(), v.size(), 1, fs), amp * f / fs, 1e-6);
  // Twice the frequency, twice the figure; strided access reads one motor of interleaved commands.
  std::vector<float> inter;
  for (const auto& r : sine(1000, fs, amp, 2 * f, 0.5, 2)) inter.insert(inter.end(), r.begin(), r.end());
  EXPECT_NEAR(spectral_smoothness(inter.data() + 1, 1000, 2, fs), 2 * amp * f / fs, 1e-6);
  // A constant has no content above DC.
  std::vector<float> c(500, 0.4f);
  EXPECT_NEAR(spectral_smoothness(c.data(), c.size(), 1, fs), 0.0, 1e-9);
}

TEST(Actuation, HoldStdChangeAndSmoothnessOfKnownSeries) {
  const double fs = 650;
  // Hold window: a sine of amplitude 0.1 has std 0.1 / sqrt(2); the span is the whole series.
  const auto u = sine(1300, fs, 0.1, 5, 0.5);
  const auto q = actuation_quality(u, fs, {{650, 1300}});
  EXPECT_NEAR(q.hold_std, 0.1 / std::sqrt(2.0), 1e-4);
  EXPECT_NEAR(q.hold_std_max, q.hold_std, 1e-12);
  EXPECT_EQ(q.hold_windows, 1u);
  // Mean |du| of a sine sampled finely: 4 A f / fs per step on average (total variation 4A per period).
  EXPECT_NEAR(q.mean_abs_change, 4 * 0.1 * 5 / fs, 1e-5);
  EXPECT_NEAR(q.smoothness, 0.1 * 5 / fs, 1e-6);
  EXPECT_EQ(q.samples, 1300u);
}

TEST(Actuation, HoldStdIsPerMotorNotAcrossMotors) {
  // Motors at different constant levels (a steady torque) do not count as unsteady.
  CommandSeries u(100, {0.3f, 0.5f, 0.4f, 0.6f});
  const auto q = actuation_quality(u, 100, {{0, 100}});
  EXPECT_NEAR(q.hold_std, 0.0, 1e-9);
  EXPECT_NEAR(q.mean_abs_change, 0.0, 1e-9);
  // A step on one motor: std of a 50/50 two-level series is half the step, averaged over 4 motors.
  for (int k = 50; k < 100; ++k) u[k][0] = 0.5f;
  const auto s = actuation_quality(u, 100, {{0, 100}});
  EXPECT_NEAR(s.hold_std, 0.1 / 4, 1e-6);
  EXPECT_NEAR(s.mean_abs_change, 0.2 / 99 / 4, 1e-7);
}

TEST(Actuation, MissingFiguresAreNaNNotZero) {
  const auto q = actuation_quality({}, 650, {});
  EXPECT_TRUE(std::isnan(q.hold_std));
  EXPECT_TRUE(std::isnan(q.smoothness));
  const auto r = actuation_quality(sine(100, 650, 0.1, 5, 0.5), 650, {});
  EXPECT_TRUE(std::isnan(r.hold_std)) << "no hold window";
  EXPECT_FALSE(std::isnan(r.smoothness));
  // Averages skip NaN and keep the worst hold.
  ActuationQuality a = r, b = r;
  a.hold_std = 0.01, a.hold_std_max = 0.02;
  const auto avg = average({a, b});
  EXPECT_DOUBLE_EQ(avg.hold_std, 0.01);
  EXPECT_DOUBLE_EQ(avg.hold_std_max, 0.02);
}

TEST(Actuation, SaturationCountsStepsWithAnyMotorAtTheFloorOrCeiling) {
  // 100 steps at 0.5 with a corner's drop: motor 2 at 0.0 for steps 10-12 (3 steps), motor 0 at 0.97 on
  // step 50 and motor 3 at 0.03 on the same step (one step, two motors), motor 1 at exactly the limits on
  // steps 70 and 80 (not beyond them: not counted).
  CommandSeries u(100, {0.5f, 0.5f, 0.5f, 0.5f});
  for (int k = 10; k < 13; ++k) u[k][2] = 0.0f;
  u[50][0] = 0.97f, u[50][3] = 0.03f;
  u[70][1] = kCommandFloor, u[80][1] = kCommandCeiling;
  const auto q = actuation_quality(u, 650, {});
  EXPECT_NEAR(q.saturated_fraction, 4.0 / 100, 1e-12);
  // The largest one-step change of any motor: 0.5 -> 0.0 and back (0.5), more than 0.5 -> 0.97 (0.47)
  // and the 0.45 steps to the limits.
  EXPECT_NEAR(q.max_abs_change, 0.5, 1e-6);
  // The span counts too: steps 40-60 hold only the two-motor step.
  const auto w = actuation_quality(u, 650, {}, {40, 60});
  EXPECT_NEAR(w.saturated_fraction, 1.0 / 20, 1e-12);
  EXPECT_NEAR(w.max_abs_change, 0.47, 1e-6);
  // Smooth commands inside the limits: none.
  const auto s = actuation_quality(sine(650, 650, 0.3, 2, 0.5), 650, {});
  EXPECT_DOUBLE_EQ(s.saturated_fraction, 0.0);
  EXPECT_NEAR(s.max_abs_change, 0.3 * 2 * M_PI * 2 / 650, 1e-5);  // the sine's steepest step: A w / fs
  // Averages: the mean fraction, the worst change; missing figures stay NaN.
  const auto avg = average({q, s});
  EXPECT_NEAR(avg.saturated_fraction, 2.0 / 100, 1e-12);
  EXPECT_NEAR(avg.max_abs_change, 0.5, 1e-6);
  const auto none = actuation_quality({}, 650, {});
  EXPECT_TRUE(std::isnan(none.saturated_fraction));
  EXPECT_TRUE(std::isnan(none.max_abs_change));
}

// Without the spectral figure (training's periodic evals) every other figure is the same; Sm is NaN,
// and averages skip it.
TEST(Actuation, SpectralSmoothnessCanBeLeftOut) {
  const auto u = sine(650, 650, 0.1, 5, 0.5);
  const auto full = actuation_quality(u, 650, {{0, 650}});
  const auto lean = actuation_quality(u, 650, {{0, 650}}, {}, false);
  EXPECT_GT(full.smoothness, 0.0);
  EXPECT_TRUE(std::isnan(lean.smoothness));
  EXPECT_DOUBLE_EQ(lean.hold_std, full.hold_std);
  EXPECT_DOUBLE_EQ(lean.mean_abs_change, full.mean_abs_change);
  EXPECT_DOUBLE_EQ(lean.saturated_fraction, full.saturated_fraction);
  EXPECT_DOUBLE_EQ(lean.max_abs_change, full.max_abs_change);
  EXPECT_DOUBLE_EQ(average({lean, full}).smoothness, full.smoothness);
}

}  // namespace
}  // namespace nnfc::metrics
