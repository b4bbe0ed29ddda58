// Actuation quality: how smoothly a controller drives its motors (CONVENTIONS.md, "Smoothness of
// actuation"). One implementation for `nnfc eval`, `nnfc fly`, `nnfc train` and the robustness suite.
// Commands are sampled at the rate they are issued (650 Hz for a policy run on every gyro sample).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace nnfc::metrics {

// Normalized motor commands (0..1) below this count as at the floor, above kCommandCeiling at the ceiling.
inline constexpr float kCommandFloor = 0.05f, kCommandCeiling = 0.95f;

// One motor-command vector per control step (normalized commands, one value per motor).
using CommandSeries = std::vector<std::vector<float>>;

// Half-open sample range [first, last) of a CommandSeries.
struct Window {
  std::size_t first = 0, last = 0;
  std::size_t size() const { return last > first ? last - first : 0; }
};

struct ActuationQuality {
  // Standard deviation of each motor's command over a window in which the target does not move, averaged
  // over the motors; mean and worst over the hold windows. NaN when there is no hold window.
  double hold_std = 0, hold_std_max = 0;
  // Mean |u_k - u_{k-1}| per control step, averaged over motors (the whole series).
  double mean_abs_change = 0;
  // CAPS spectral smoothness Sm = 2 / (n f_s) sum_i M_i f_i, averaged over motors (the whole series).
  double smoothness = 0;
  // Saturation (the whole series): the fraction of control steps with any motor command at the floor
  // (< kCommandFloor) or the ceiling (> kCommandCeiling), where the motors have no authority left in one
  // direction; and the largest one-step change |u_k - u_{k-1}| of any motor (a drop to the floor and
  // back shows here, however rare). Averages over flights or starts: the mean fraction, the worst change.
  double saturated_fraction = 0;
  double max_abs_change = 0;
  double rate_hz = 0;
  std::size_t samples = 0, hold_windows = 0;
};

// CAPS' Sm of one signal x[0], x[stride], ... (n samples at fs Hz): M_i the magnitude of the i-th bin of
// the one-sided DFT (i = 1 .. n/2; the DC bin has f = 0), f_i = i fs / n. A sine of amplitude A at f gives
// A f / fs, so the figure is in command units and rises with both amplitude and frequency.
double spectral_smoothness(const float* x, std::size_t n, std::size_t stride, double fs);

// Standard deviation per motor over the window, averaged over motors.
double window_std(const CommandSeries& u, const Window& w);

// All figures: change and smoothness over `span` (the whole series when span is empty), std over `holds`.
// spectral false: smoothness is left NaN (its DFT is most of the cost; for evals that do not report it).
ActuationQuality actuation_quality(const CommandSeries& u, double rate_hz, const std::vector<Window>& holds,
                                   Window span = {}, bool spectral = true);

// Averages over several flights or starts (NaN entries are skipped; hold_std_max is the worst).
ActuationQuality average(const std::vector<ActuationQuality>& qs);

}  // namespace nnfc::metrics
