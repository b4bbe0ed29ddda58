#include "modules/estimator/estimator.h"

#include "modules/estimator/estimator_params.h"

namespace nnfc::estimator {

using core::Vec3;

bool Estimator::init() {
  if (ctx_.params.add(kParams) != core::ParamResult::Ok) return false;
  gyro_sub_.subscribe(ctx_.topics.sensor_gyro);
  accel_sub_.subscribe(ctx_.topics.sensor_accel);
  odom_sub_.subscribe(ctx_.topics.vehicle_odometry);
  motors_sub_.subscribe(ctx_.topics.actuator_motors);
  status_sub_.subscribe(ctx_.topics.vehicle_status);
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
  const int fac = p.find("THR_MDL_FAC");
  hte_.configure(p.get(p.find("HTE_TAU")), p.get(p.find("HTE_THR_RANGE")), ctx_.airframe, fac >= 0 ? p.get(fac) : 0.f,
                 p.get(p.find("HTE_MOT_TAU")));
  exf_.configure(p.get(p.find("EXF_TAU")), ctx_.airframe.mass);
}

void Estimator::update_hover_thrust(const msg::sensor_accel_s& accel) {
  // Published also while off (HTE_TAU 0: ratio 1), so that switching it off in flight takes back its scale.
  if (!accel.timestamp_sample || accel.timestamp_sample == last_accel_sample_) return;
  const float dt = last_accel_sample_ ? (accel.timestamp_sample - last_accel_sample_) * 1e-6f : 0.f;
  last_accel_sample_ = accel.timestamp_sample;
  msg::actuator_motors_s m{};
  motors_sub_.copy(m);
  // Flying: armed, not landed by the commander's detector and higher than kMinHeightM above home (the
  // ground's push on the legs reads as thrust while the detector is still deciding, at touchdown and
  // spool-up). A board without a commander (the trainer's deployed eval, whose starts are in the air)
  // has no status and no home and is taken as flying.
  msg::vehicle_status_s st{};
  status_sub_.copy(st);
  const bool armed = st.arming_state == msg::vehicle_status_s::kArmingStateArmed;
  if (st.timestamp && !armed) hte_.reset();
  const auto& home = ctx_.topics.home_position;
  const FilterOutput& o = filter_->output();
  const bool high = !home.published() || (o.position_valid && home.latest().z - o.position.z > kMinHeightM);
  const float f[3] = {accel.x, accel.y, accel.z};
  const bool flying = high && (!st.timestamp || (armed && !st.landed));
  hte_.update(f, m.control, m.timestamp ? msg::actuator_motors_s::kMaxMotors : 0, dt, flying);
  if (exf_.enabled()) {
    exf_.update(f, o.attitude, hte_.thrust_now(), dt, flying && o.attitude_valid);
    msg::external_force_estimate_s e{};
    e.timestamp = ctx_.clock.now_us();
    e.timestamp_sample = accel.timestamp_sample;
    exf_.force().to(e.force);
    e.valid = exf_.valid();
    ctx_.topics.external_force_estimate.publish(e);
  }
  // 50 Hz on average whatever the sample period (a gap restarts the schedule).
  if (accel.timestamp_sample < next_hte_publish_) return;
  next_hte_publish_ += kHtePublishIntervalUs;
  if (next_hte_publish_ <= accel.timestamp_sample) next_hte_publish_ = accel.timestamp_sample + kHtePublishIntervalUs;
  msg::hover_thrust_estimate_s h{};
  h.timestamp = ctx_.clock.now_us();
  h.timestamp_sample = accel.timestamp_sample;
  h.thrust_ratio = hte_.ratio();
  h.hover_thrust = hte_.hover_command();
  h.valid = hte_.valid();
  ctx_.topics.hover_thrust_estimate.publish(h);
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
    update_hover_thrust(accel);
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
