// Axis ticks: "nice" positions (1, 2 or 5 times a power of ten) and their labels, with one number of
// decimals per axis, SI suffixes for large values ("20M", not "20000000") and scientific notation for
// tiny ones ("5e-5").
#pragma once
#include <string>
#include <vector>

namespace nnfc::plot {

// Tick positions covering [lo, hi] in steps of 1, 2 or 5 x 10^k, about `target` of them (at least two
// where the range allows). Empty for an empty or non-finite range.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// Labels for evenly spaced ticks (as nice_ticks gives), all with the same number of decimals:
//   {0, 0.25, 0.5}        -> "0.00", "0.25", "0.50"
//   {0, 5e6, 1e7, 1.5e7}  -> "0", "5M", "10M", "15M"
//   {0, 2e-5, 4e-5}       -> "0", "2e-5", "4e-5"
std::vector<std::string> tick_labels(const std::vector<double>& ticks);

}  // namespace nnfc::plot
