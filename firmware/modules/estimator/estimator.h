// The estimator module: sensor_gyro (+ sensor_accel) and vehicle_odometry in, a StateFilter in between,
// vehicle_angular_velocity (low-passed, with its derivative) and vehicle_attitude out on every gyro
// sample (650 Hz on the paper's board), vehicle_local_position out on every external estimate (its
// position carried forward over the estimate's latency with its velocity; while the external estimate is
// lost, at 100 Hz with the position invalid and the dead-reckoned vertical velocity), and
// hover_thrust_estimate at 50 Hz (ratio 1 while the hover thrust estimator is off, HTE_TAU 0), and
// external_force_estimate on every accelerometer sample while EXF_TAU > 0.
#pragma once
#include "core/context.h"
#include "core/low_pass_filter.h"
#include "modules/estimator/external_force_estimator.h"
#include "modules/estimator/hover_thrust_estimator.h"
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
  void update_hover_thrust(const msg::sensor_accel_s& accel);
  core::Context& ctx_;
  ExternalPoseFilter default_filter_;
  StateFilter* filter_;
  core::Subscription<msg::sensor_gyro_s> gyro_sub_;
  core::Subscription<msg::sensor_accel_s> accel_sub_;
  core::Subscription<msg::vehicle_odometry_s> odom_sub_;
  core::Subscription<msg::actuator_motors_s> motors_sub_;
  core::Subscription<msg::vehicle_status_s> status_sub_;
  HoverThrustEstimator hte_;
  ExternalForceEstimator exf_;
  uint64_t last_accel_sample_ = 0, next_hte_publish_ = 0;
  static constexpr uint64_t kHtePublishIntervalUs = 20000;
  static constexpr float kMinHeightM = 0.5f;  // the hover thrust estimator learns only above this
  core::LowPassFilter2 gyro_lpf_[3], dgyro_lpf_[3];
  core::Vec3 last_rate_;
  uint64_t last_gyro_sample_ = 0;
  uint32_t param_generation_ = 0;
  bool filters_started_ = false;
  static constexpr uint64_t kLostPublishIntervalUs = 10000;  // 100 Hz, the external estimate's rate
  uint64_t last_lost_publish_ = 0;
};

}  // namespace nnfc::estimator
