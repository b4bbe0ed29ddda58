// What a flight controller sees of a simulated vehicle: IMU samples (gyro, accelerometer) with noise,
// bias and a sample rate, and a state estimate standing in for an EKF fed by motion capture (noise,
// update rate, latency). Feed them the truth after every simulator step; they say when a new sample is out.
// Each model owns its random stream (seed, stream), so results are deterministic.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>

#include "sim/random.h"
#include "sim/robot_config.h"

namespace nnfc::sim {

struct ImuSample {
  double time = 0;                 // s, when the sample was taken
  Eigen::Vector3d gyro{0, 0, 0};   // rad/s, body FRD
  Eigen::Vector3d accel{0, 0, 0};  // m/s^2 specific force, body FRD (level at rest: (0, 0, -g))
};

class ImuModel {
 public:
  ImuModel(const ImuAxisConfig& gyro, const ImuAxisConfig& accel, uint64_t seed, uint64_t stream = 0);
  // Truth at time t; returns true when a new sample was taken (then sample() holds it). Samples are
  // taken at multiples of 1/gyro.rate_hz (the accelerometer is sampled with the gyro). The accelerometer
  // reads the mean specific force of the truths given since the last sample, as a real IMU's delta
  // velocity does: a touchdown's stop shows in it whichever physics step it falls in.
  bool update(double t, const Eigen::Vector3d& angular_velocity_body, const Eigen::Vector3d& specific_force_body);
  const ImuSample& sample() const { return sample_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }

 private:
  ImuAxisConfig gyro_cfg_, accel_cfg_;
  Rng rng_;
  Eigen::Vector3d gyro_bias_, accel_bias_;
  double next_time_ = 0;
  double last_time_ = 0;
  Eigen::Vector3d force_sum_{0, 0, 0};  // specific force summed since the last sample
  int force_n_ = 0;
  ImuSample sample_;
};

struct Estimate {
  double time = 0;                    // s, when the underlying measurement was taken (time_available - latency)
  double time_available = 0;          // s, when the flight controller gets it
  Eigen::Vector3d position{0, 0, 0};  // world NED, m
  Eigen::Vector3d velocity{0, 0, 0};  // world NED, m/s
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD -> world NED
};

class EstimateModel {
 public:
  EstimateModel(const EstimateConfig& config, uint64_t seed, uint64_t stream = 0);
  // Truth at time t; returns true when a new estimate became available (then latest() holds it).
  bool update(double t, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
              const Eigen::Quaterniond& attitude);
  const Estimate& latest() const { return latest_; }
  bool has_estimate() const { return has_; }

 private:
  EstimateConfig cfg_;
  Rng rng_;
  double next_time_ = 0;
  std::deque<Estimate> in_flight_;
  Estimate latest_;
  bool has_ = false;
};

}  // namespace nnfc::sim
