#include "sim/sensors.h"

#include <cmath>

namespace nnfc::sim {
namespace {
Eigen::Vector3d normal3(Rng& r, double std) {
  const double x = r.normal(), y = r.normal(), z = r.normal();
  return Eigen::Vector3d(x, y, z) * std;
}
}  // namespace

ImuModel::ImuModel(const ImuAxisConfig& gyro, const ImuAxisConfig& accel, uint64_t seed, uint64_t stream)
    : gyro_cfg_(gyro), accel_cfg_(accel), rng_(seed ^ 0x1A0ull, stream) {
  gyro_bias_ = normal3(rng_, gyro.bias_std);
  accel_bias_ = normal3(rng_, accel.bias_std);
}

bool ImuModel::update(double t, const Eigen::Vector3d& omega, const Eigen::Vector3d& specific_force) {
  force_sum_ += specific_force;
  ++force_n_;
  // Small tolerance so that t = k/rate computed by repeated addition still samples.
  if (t + 1e-9 < next_time_) return false;
  const double since = sample_.time == 0 && last_time_ == 0 ? 0.0 : t - last_time_;
  if (since > 0) {
    gyro_bias_ += normal3(rng_, gyro_cfg_.bias_walk_std * std::sqrt(since));
    accel_bias_ += normal3(rng_, accel_cfg_.bias_walk_std * std::sqrt(since));
  }
  sample_.time = t;
  sample_.gyro = omega + gyro_bias_ + normal3(rng_, gyro_cfg_.noise_std);
  sample_.accel = force_sum_ / force_n_ + accel_bias_ + normal3(rng_, accel_cfg_.noise_std);
  force_sum_.setZero();
  force_n_ = 0;
  last_time_ = t;
  const double period = 1.0 / gyro_cfg_.rate_hz;
  next_time_ = std::floor((t + 1e-9) / period + 1.0) * period;
  return true;
}

EstimateModel::EstimateModel(const EstimateConfig& config, uint64_t seed, uint64_t stream)
    : cfg_(config), rng_(seed ^ 0xE57ull, stream) {}

bool EstimateModel::update(double t, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                           const Eigen::Quaterniond& attitude) {
  if (t + 1e-9 >= next_time_) {  // take a measurement now, deliver it after the latency
    Estimate e;
    e.time = t;
    e.time_available = t + cfg_.latency_ms * 1e-3;
    e.position = position + normal3(rng_, cfg_.position_noise_std);
    e.velocity = velocity + normal3(rng_, cfg_.velocity_noise_std);
    const Eigen::Vector3d rot = normal3(rng_, cfg_.attitude_noise_std);  // small body-frame rotation error
    const double angle = rot.norm();
    Eigen::Quaterniond dq = Eigen::Quaterniond::Identity();
    if (angle > 0) dq = Eigen::Quaterniond(Eigen::AngleAxisd(angle, rot / angle));
    e.attitude = (attitude * dq).normalized();
    in_flight_.push_back(e);
    const double period = 1.0 / cfg_.rate_hz;
    next_time_ = std::floor((t + 1e-9) / period + 1.0) * period;
  }
  bool fresh = false;
  while (!in_flight_.empty() && in_flight_.front().time_available <= t + 1e-9) {
    latest_ = in_flight_.front();
    in_flight_.pop_front();
    has_ = fresh = true;
  }
  return fresh;
}

}  // namespace nnfc::sim
