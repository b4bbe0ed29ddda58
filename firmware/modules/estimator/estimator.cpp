#include "modules/estimator/estimator.h"

#include "modules/estimator/estimator_params.h"

namespace nnfc::estimator {

using core::Vec3;

bool Estimator::init() {
  if (ctx_.params.add(kParams) != core::ParamResult::Ok) return false;
  gyro_sub_.subscribe(ctx_.topics.sensor_gyro);
  accel_sub_.subscribe(ctx_.topics.sensor_accel);
  odom_sub_.subscribe(ctx_.topics.vehicle_odometry);
  update_params();
  return trigger_on(ctx_.topics.sensor_gyro) && trigger_on(ctx_.topics.vehicle_odometry);
}

void Estimator::update_params() {
  const core::Params& p = ctx_.params;
  param_generation_ = p.generation();
  float rate = p.get(p.find("IMU_GYRO_RATEMAX"));
  for (int i = 0; i < 3; ++i) {
    gyro_lpf_[i].set_cutoff(rate, p.get(p.find("IMU_GYRO_CUTOFF")));
    dgyro_lpf_[i].set_cutoff(rate, p.get(p.find("IMU_DGYRO_CUTOFF")));
  }
  filters_started_ = false;
}

void Estimator::run() {
  if (ctx_.params.generation() != param_generation_) update_params();
  const uint64_t now = ctx_.clock.now_us();
  auto& t = ctx_.topics;

  msg::vehicle_odometry_s odom;
  bool new_odom = odom_sub_.update(odom);
  if (new_odom) filter_->correct(odom);

  msg::sensor_gyro_s gyro;
  if (gyro_sub_.update(gyro)) {
    msg::sensor_accel_s accel{};
    accel_sub_.copy(accel);
    filter_->predict(gyro, accel);
    Vec3 raw{gyro.x, gyro.y, gyro.z};
    if (!filters_started_) {
      for (int i = 0; i < 3; ++i) {
        gyro_lpf_[i].reset(raw[i]);
        dgyro_lpf_[i].reset(0.f);
      }
      last_rate_ = raw;
      filters_started_ = true;
    }
    Vec3 rate;
    for (int i = 0; i < 3; ++i) rate[i] = gyro_lpf_[i].apply(raw[i]);
    float dt = last_gyro_sample_ ? (gyro.timestamp_sample - last_gyro_sample_) * 1e-6f : 0.f;
    last_gyro_sample_ = gyro.timestamp_sample;
    Vec3 d;
    for (int i = 0; i < 3; ++i) d[i] = dgyro_lpf_[i].apply(dt > 0 ? (rate[i] - last_rate_[i]) / dt : 0.f);
    last_rate_ = rate;

    msg::vehicle_angular_velocity_s av{};
    av.timestamp = now;
    av.timestamp_sample = gyro.timestamp_sample;
    rate.to(av.xyz);
    d.to(av.xyz_derivative);

    const FilterOutput& o = filter_->output();
    if (o.attitude_valid) {
      msg::vehicle_attitude_s att{};
      att.timestamp = now;
      att.timestamp_sample = o.timestamp_sample;
      o.attitude.to(att.q);
      t.vehicle_attitude.publish(att);
    }
    // Angular velocity last: it triggers the controllers, which then see this sample's attitude.
    t.vehicle_angular_velocity.publish(av);
  }

  // Without an external estimate, keep publishing at its rate what is still known (heading, vertical
  // velocity while dead-reckoned), position marked invalid: what a descent without position flies on.
  const FilterOutput& out = filter_->output();
  const bool dead_reckoning = !new_odom && out.odometry_lost && out.attitude_valid &&
                              out.timestamp_sample >= last_lost_publish_ + kLostPublishIntervalUs;
  if (dead_reckoning) last_lost_publish_ = out.timestamp_sample;
  if (new_odom || dead_reckoning) {
    const FilterOutput& o = out;
    msg::vehicle_local_position_s lp{};
    lp.timestamp = now;
    lp.timestamp_sample = new_odom ? odom.timestamp_sample : o.timestamp_sample;
    lp.x = o.position.x, lp.y = o.position.y, lp.z = o.position.z;
    lp.vx = o.velocity.x, lp.vy = o.velocity.y, lp.vz = o.velocity.z;
    lp.ax = o.acceleration.x, lp.ay = o.acceleration.y, lp.az = o.acceleration.z;
    lp.heading = o.attitude.yaw();
    lp.xy_valid = lp.z_valid = o.position_valid;
    lp.v_xy_valid = o.velocity_valid;
    lp.v_z_valid = o.velocity_valid || o.vertical_velocity_valid;
    t.vehicle_local_position.publish(lp);
  }
}

}  // namespace nnfc::estimator
