// Adam over a flat parameter vector (PyTorch's update rule, with optional gradient-norm clipping).
#pragma once
#include <cmath>
#include <vector>

namespace nnfc::learn {

class Adam {
 public:
  explicit Adam(std::size_t n, float beta1 = 0.9f, float beta2 = 0.999f, float eps = 1e-8f)
      : m_(n, 0.f), v_(n, 0.f), b1_(beta1), b2_(beta2), eps_(eps) {}

  void step(std::vector<float>& params, const std::vector<float>& grad, float lr) {
    ++t_;
    const float c1 = 1.f - std::pow(b1_, static_cast<float>(t_));
    const float c2 = 1.f - std::pow(b2_, static_cast<float>(t_));
    const float step = lr / c1;
    const float inv_sqrt_c2 = 1.f / std::sqrt(c2);
    for (std::size_t i = 0; i < params.size(); ++i) {
      m_[i] = b1_ * m_[i] + (1.f - b1_) * grad[i];
      v_[i] = b2_ * v_[i] + (1.f - b2_) * grad[i] * grad[i];
      params[i] -= step * m_[i] / (std::sqrt(v_[i]) * inv_sqrt_c2 + eps_);
    }
  }
  long steps() const { return t_; }
  std::vector<float>& m() { return m_; }
  std::vector<float>& v() { return v_; }
  const std::vector<float>& m() const { return m_; }
  const std::vector<float>& v() const { return v_; }
  void set_steps(long t) { t_ = t; }

 private:
  std::vector<float> m_, v_;
  float b1_, b2_, eps_;
  long t_ = 0;
};

// Scales grad so its L2 norm is at most max_norm; returns the norm before scaling.
inline float clip_grad_norm(std::vector<float>& grad, float max_norm) {
  double s = 0;
  for (float g : grad) s += static_cast<double>(g) * g;
  const float norm = static_cast<float>(std::sqrt(s));
  if (max_norm > 0.f && norm > max_norm) {
    const float k = max_norm / (norm + 1e-6f);
    for (float& g : grad) g *= k;
  }
  return norm;
}

}  // namespace nnfc::learn
