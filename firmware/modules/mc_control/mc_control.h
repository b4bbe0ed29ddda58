// The classical multicopter controller as one module, run on every vehicle_angular_velocity publish:
// position/velocity loops (on new vehicle_local_position) -> attitude loop -> rate loop -> control
// allocation -> actuator_motors. vehicle_control_mode says which stages run; when allocation is off
// (another mode drives the motors) it keeps its integrators reset so that taking over again is smooth.
// Intermediate setpoints are published for logging (vehicle_attitude_setpoint, vehicle_rates_setpoint,
// vehicle_torque_setpoint, vehicle_thrust_setpoint). A mode that disables the outer loops supplies the
// inner setpoint itself: with velocity control off the attitude loop follows vehicle_attitude_setpoint,
// with attitude control off the rate loop follows vehicle_rates_setpoint (as PX4's attitude/rate modes).
#pragma once
#include "core/context.h"
#include "modules/mc_control/attitude_control.h"
#include "modules/mc_control/control_allocation.h"
#include "modules/mc_control/position_control.h"
#include "modules/mc_control/rate_control.h"

namespace nnfc::mc_control {

class McControl final : public core::WorkItem {
 public:
  explicit McControl(core::Context& ctx) : core::WorkItem(ctx.queue), ctx_(ctx) {}
  // Adds the parameters, builds the allocation from the airframe, subscribes. False (with nothing
  // running) if the airframe cannot be allocated or the parameters clash.
  bool init();
  void run() override;

  const ControlAllocation& allocation() const { return allocation_; }
  const RateControl& rate_control() const { return rate_; }
  const PositionControl& position_control() const { return position_; }

 private:
  void update_params();
  void reset_controllers();
  void publish_motors_off(uint64_t now, uint64_t sample);

  core::Context& ctx_;
  PositionControl position_;
  AttitudeControl attitude_;
  RateControl rate_;
  ControlAllocation allocation_;

  core::Subscription<msg::vehicle_angular_velocity_s> angvel_sub_;
  core::Subscription<msg::vehicle_attitude_s> att_sub_;
  core::Subscription<msg::vehicle_local_position_s> lpos_sub_;
  core::Subscription<msg::trajectory_setpoint_s> traj_sub_;
  core::Subscription<msg::vehicle_control_mode_s> mode_sub_;
  core::Subscription<msg::vehicle_status_s> status_sub_;
  core::Subscription<msg::vehicle_attitude_setpoint_s> att_sp_sub_;  // input when velocity control is off
  core::Subscription<msg::vehicle_rates_setpoint_s> rates_sp_sub_;   // input when attitude control is off

  uint32_t param_generation_ = 0;
  int p_base_ = -1;
  float thr_mdl_fac_ = 0;
  core::Vec3 inertia_;
  float mass_ = 1;

  AttitudeSetpoint att_sp_;
  bool have_att_sp_ = false;
  uint64_t last_lpos_sample_ = 0;
  uint64_t last_rate_sample_ = 0;
  int saturation_[3] = {0, 0, 0};
  bool was_active_ = false;
  float hold_[3] = {0, 0, 0};  // position held when no setpoint has come yet
  float hold_yaw_ = 0;
  bool holding_ = false;
};

}  // namespace nnfc::mc_control
