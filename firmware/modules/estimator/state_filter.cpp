#include "modules/estimator/state_filter.h"

#include <math.h>

namespace nnfc::estimator {

using core::Quat;
using core::Vec3;

void ExternalPoseFilter::predict(const msg::sensor_gyro_s& g, const msg::sensor_accel_s& a) {
  Vec3 w{g.x, g.y, g.z};
  float dt = last_gyro_t_ ? (g.timestamp_sample - last_gyro_t_) * 1e-6f : 0.f;
  if (dt < 0.f || dt > 0.05f) dt = 0.f;
  last_gyro_t_ = g.timestamp_sample;
  hist_[head_] = GyroSample{g.timestamp_sample, w, dt};
  head_ = (head_ + 1) % kHistory;
  if (count_ < kHistory) ++count_;
  if (out_.attitude_valid && dt > 0.f)
    out_.attitude = (out_.attitude * Quat::from_rotation_vector(w * dt)).normalized();
  out_.timestamp_sample = g.timestamp_sample;
  out_.acceleration = out_.attitude.rotate(Vec3{a.x, a.y, a.z}) + Vec3{0, 0, core::kGravity};
  if (out_.attitude_valid) vz_dead_reckoned_ += (out_.acceleration.z - accel_bias_z_) * dt;
  const uint64_t since =
      odom_arrival_t_ && g.timestamp_sample > odom_arrival_t_ ? g.timestamp_sample - odom_arrival_t_ : 0;
  if (since > FilterOutput::kOdometryLostUs) {
    out_.odometry_lost = true;
    out_.position_valid = out_.velocity_valid = false;
    out_.vertical_velocity_valid = out_.attitude_valid && vz_seeded_ && since < FilterOutput::kDeadReckonUs;
    out_.velocity.z = vz_dead_reckoned_;
  }
  if (out_.position_valid) {
    float age = (g.timestamp_sample - ext_t_) * 1e-6f;
    out_.position = ext_pos_ + ext_vel_ * core::clamp(age, 0.f, 0.2f);
  }
}

void ExternalPoseFilter::correct(const msg::vehicle_odometry_s& o) {
  Quat q = Quat::from(o.q);
  if (q.finite() && q.norm() > 0.5f) {
    q = q.normalized();
    // Re-apply the gyro samples taken after the measurement's sample time (oldest first).
    for (int k = count_; k > 0; --k) {
      const GyroSample& s = hist_[(head_ - k + kHistory) % kHistory];
      if (s.t > o.timestamp_sample && s.dt > 0.f) q = q * Quat::from_rotation_vector(s.w * s.dt);
    }
    out_.attitude = q.normalized();
    out_.attitude_valid = true;
  }
  Vec3 p = Vec3::from(o.position), v = Vec3::from(o.velocity);
  const float since_last =
      odom_arrival_t_ && last_gyro_t_ > odom_arrival_t_ ? (last_gyro_t_ - odom_arrival_t_) * 1e-6f : 0.f;
  odom_arrival_t_ = last_gyro_t_ ? last_gyro_t_ : 1;
  out_.odometry_lost = false;
  out_.velocity_valid = out_.vertical_velocity_valid = v.finite();
  if (v.finite()) {
    ext_vel_ = v;
    out_.velocity = v;
    // The dead-reckoned vz follows the estimate (complementary filter, 0.2 s) and learns the
    // accelerometer's vertical bias from it (2.5 s), so that it drifts little once the estimate is gone.
    if (!vz_seeded_ || since_last <= 0.f || since_last > 0.05f) {
      vz_dead_reckoned_ = v.z;
      vz_seeded_ = true;
    } else {
      const float e = v.z - vz_dead_reckoned_;
      vz_dead_reckoned_ += kVzGain * since_last * e;
      accel_bias_z_ = core::clamp(accel_bias_z_ - kAccelBiasGain * since_last * e, -1.f, 1.f);
    }
  } else {
    vz_seeded_ = false;  // a pose-only source: nothing to dead-reckon from
  }
  if (p.finite()) {
    ext_pos_ = p;
    ext_t_ = o.timestamp_sample;
    out_.position_valid = true;
    float age = last_gyro_t_ > ext_t_ ? (last_gyro_t_ - ext_t_) * 1e-6f : 0.f;
    out_.position = ext_pos_ + (out_.velocity_valid ? ext_vel_ : Vec3{}) * core::clamp(age, 0.f, 0.2f);
  } else {
    out_.position_valid = false;
  }
}

}  // namespace nnfc::estimator
