// Signal helpers for identification on a uniform grid: a zero-phase low-pass (2nd-order Butterworth run
// forward and backward) and the central-difference derivative. The same filter goes on both sides of
// each regression, so the equations still hold for the filtered signals and the filter adds no lag.
#pragma once
#include <vector>

namespace nnfc::sysid {

// Zero-phase low-pass at cutoff_hz for samples at rate_hz (cutoff clamped below Nyquist).
std::vector<double> filtfilt_lowpass(const std::vector<double>& x, double cutoff_hz, double rate_hz);
// d/dt by central differences (one-sided at the ends).
std::vector<double> derivative(const std::vector<double>& x, double dt);

}  // namespace nnfc::sysid
