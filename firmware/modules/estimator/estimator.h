// The estimator module: sensor_gyro (+ sensor_accel) and vehicle_odometry in, a StateFilter in between,
// vehicle_angular_velocity (low-passed, with its derivative) and vehicle_attitude out on every gyro
// sample (650 Hz on the paper's board), vehicle_local_position out on every external estimate (its
// position carried forward over the estimate's latency with its velocity; while the external estimate is
// lost, at 100 Hz with the position invalid and the dead-reckoned vertical velocity).
#pragma once
#include "core/context.h"
#include "core/low_pass_filter.h"
#include "modules/estimator/state_filter.h"

namespace nnfc::estimator {

class Estimator final : public core::WorkItem {
 public:
  // `filter` defaults to the ExternalPoseFilter inside the module; a board may pass its own.
  explicit Estimator(core::Context& ctx, StateFilter* filter = nullptr)
      : core::WorkItem(ctx.queue), ctx_(ctx), filter_(filter ? filter : &default_filter_) {}
  bool init();
  void run() override;

 private:
  void update_params();
  core::Context& ctx_;
  ExternalPoseFilter default_filter_;
  StateFilter* filter_;
  core::Subscription<msg::sensor_gyro_s> gyro_sub_;
  core::Subscription<msg::sensor_accel_s> accel_sub_;
  core::Subscription<msg::vehicle_odometry_s> odom_sub_;
  core::LowPassFilter2 gyro_lpf_[3], dgyro_lpf_[3];
  core::Vec3 last_rate_;
  uint64_t last_gyro_sample_ = 0;
  uint32_t param_generation_ = 0;
  bool filters_started_ = false;
  static constexpr uint64_t kLostPublishIntervalUs = 10000;  // 100 Hz, the external estimate's rate
  uint64_t last_lost_publish_ = 0;
};

}  // namespace nnfc::estimator
