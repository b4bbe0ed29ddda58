// Running mean and variance over batches (parallel-merge form, in double), used to normalize
// observations and values. The observation normalization is folded into the first exported layer.
#pragma once
#include <cmath>
#include <vector>

namespace nnfc::learn {

class RunningStats {
 public:
  explicit RunningStats(int dim = 1) : mean_(dim, 0.0), var_(dim, 1.0) {}
  int dim() const { return static_cast<int>(mean_.size()); }

  // data: dim x n, column-major (one sample per column).
  void update(const float* data, long n) {
    if (n <= 0) return;
    const int d = dim();
    for (int k = 0; k < d; ++k) {
      double s = 0, s2 = 0;
      for (long i = 0; i < n; ++i) s += data[i * d + k];
      const double bm = s / n;
      for (long i = 0; i < n; ++i) {
        const double e = data[i * d + k] - bm;
        s2 += e * e;
      }
      const double bv = s2 / n;
      const double tot = count_ + n;
      const double delta = bm - mean_[k];
      const double m2 = var_[k] * count_ + bv * n + delta * delta * count_ * n / tot;
      mean_[k] += delta * n / tot;
      var_[k] = m2 / tot;
    }
    count_ += n;
  }
  float mean(int k) const { return static_cast<float>(mean_[k]); }
  float inv_std(int k) const { return static_cast<float>(1.0 / std::sqrt(var_[k] + eps)); }
  float stddev(int k) const { return static_cast<float>(std::sqrt(var_[k] + eps)); }
  double count() const { return count_; }
  std::vector<double>& raw_mean() { return mean_; }
  std::vector<double>& raw_var() { return var_; }
  double& raw_count() { return count_; }
  const std::vector<double>& raw_mean() const { return mean_; }
  const std::vector<double>& raw_var() const { return var_; }
  double raw_count() const { return count_; }

  static constexpr double eps = 1e-5;

 private:
  std::vector<double> mean_, var_;
  double count_ = 1e-4;
};

}  // namespace nnfc::learn
