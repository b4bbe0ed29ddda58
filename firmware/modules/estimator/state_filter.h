// The estimator's filter interface: what a real filter (an EKF fusing IMU and motion capture) implements.
// The estimator module feeds it sensor topics and publishes what it returns.
#pragma once
#include "core/math.h"
#include "msg/sensor_accel.h"
#include "msg/sensor_gyro.h"
#include "msg/vehicle_odometry.h"

namespace nnfc::estimator {

struct FilterOutput {
  uint64_t timestamp_sample = 0;                // us, the time the estimate is for
  core::Quat attitude;                          // body FRD -> NED
  core::Vec3 position, velocity, acceleration;  // NED
  bool attitude_valid = false, position_valid = false, velocity_valid = false;
  // The external estimate stopped (none for kOdometryLostUs after one came): position and velocity are
  // invalid; velocity.z is dead-reckoned from the accelerometer since the last estimate and stays valid
  // (vertical_velocity_valid) for kDeadReckonUs, long enough for a descent without position.
  bool odometry_lost = false, vertical_velocity_valid = false;
  static constexpr uint64_t kOdometryLostUs = 100000;
  static constexpr uint64_t kDeadReckonUs = 10000000;
};

class StateFilter {
 public:
  // IMU sample (gyro bias-corrected by the filter if it estimates bias); accel is the latest one.
  virtual void predict(const msg::sensor_gyro_s& gyro, const msg::sensor_accel_s& accel) = 0;
  // External pose/velocity measurement (possibly delayed: timestamp_sample < now).
  virtual void correct(const msg::vehicle_odometry_s& odom) = 0;
  virtual const FilterOutput& output() const = 0;

 protected:
  ~StateFilter() = default;
};

// The default filter for motion-capture style estimates (the simulator's estimate model, a mocap feed):
// attitude from the latest external attitude, carried forward to now with the gyro samples taken since
// its (delayed) sample time, so the attitude loop gets a fresh attitude at gyro rate; position and
// velocity from the external estimate, position extrapolated over its latency with the velocity;
// acceleration from the accelerometer rotated to NED plus gravity. When the external estimate stops, the
// vertical velocity is carried on with the accelerometer (FilterOutput::odometry_lost).
class ExternalPoseFilter final : public StateFilter {
 public:
  void predict(const msg::sensor_gyro_s& gyro, const msg::sensor_accel_s& accel) override;
  void correct(const msg::vehicle_odometry_s& odom) override;
  const FilterOutput& output() const override { return out_; }

 private:
  static constexpr int kHistory = 128;  // gyro samples kept for latency compensation (~200 ms at 650 Hz)
  struct GyroSample {
    uint64_t t;
    core::Vec3 w;
    float dt;
  };
  GyroSample hist_[kHistory] = {};
  int head_ = 0, count_ = 0;
  uint64_t last_gyro_t_ = 0;
  FilterOutput out_;
  core::Vec3 ext_pos_, ext_vel_;
  uint64_t ext_t_ = 0;
  uint64_t odom_arrival_t_ = 0;  // gyro sample time when the last external estimate arrived (0: never)
  float vz_dead_reckoned_ = 0;   // m/s NED, the estimate's vz carried on with the accelerometer
  bool vz_seeded_ = false;       // the last estimate had a velocity
  float accel_bias_z_ = 0;       // m/s^2, the accelerometer's vertical bias learned against the estimate
  static constexpr float kVzGain = 5.f, kAccelBiasGain = 2.f;  // 1/s, 1/s^2
};

}  // namespace nnfc::estimator
