// Position and velocity loops (as PX4's multicopter position controller): position P -> velocity
// setpoint (limited) -> velocity PID with acceleration feed-forward -> acceleration setpoint ->
// collective thrust vector with tilt and thrust limits -> attitude setpoint (body z along the thrust,
// yaw from the setpoint). NaN components of the setpoint are not controlled (as PX4's trajectory_setpoint).
#pragma once
#include "core/math.h"

namespace nnfc::mc_control {

struct PositionGains {
  float xy_p = 0.95f, z_p = 1.f;
  float vel_xy_max = 5.f, vel_up_max = 3.f, vel_down_max = 1.5f;
  float vel_xy_p = 1.8f, vel_xy_i = 0.4f, vel_xy_d = 0.2f;
  float vel_z_p = 4.f, vel_z_i = 2.f, vel_z_d = 0.f;
  float tilt_max = 0.785f;                                     // rad
  float thr_min = 0.08f, thr_max = 1.f, thr_xy_margin = 0.3f;  // fractions of the total thrust
};

struct PositionState {
  core::Vec3 position, velocity, acceleration;  // NED
};

struct PositionSetpoint {
  float position[3];      // NaN: not controlled
  float velocity[3];      // NaN: 0 feed-forward (or not controlled if position is NaN too)
  float acceleration[3];  // NaN: 0 feed-forward
  float yaw;              // NaN: keep current heading
  float yawspeed;
};

struct AttitudeSetpoint {
  core::Quat q_d;
  float thrust = 0;         // N, collective along -z body
  float thrust_normalized;  // fraction of the airframe's total
  float yaw_rate_ff = 0;
  core::Vec3 velocity_sp, acceleration_sp;  // for logging
};

class PositionControl {
 public:
  void set_gains(const PositionGains& g) { g_ = g; }
  // mass (kg) and the total thrust available (N) come from the airframe.
  void set_vehicle(float mass, float max_total_thrust) {
    mass_ = mass;
    max_thrust_ = max_total_thrust;
  }
  void reset() { vel_int_ = core::Vec3{}; }
  AttitudeSetpoint update(const PositionState& s, const PositionSetpoint& sp, float heading, float dt);
  const core::Vec3& velocity_integral() const { return vel_int_; }

 private:
  PositionGains g_;
  float mass_ = 1, max_thrust_ = 20;
  core::Vec3 vel_int_;  // m/s^2
};

// Attitude with body z along -thrust_dir (thrust_dir: unit, world NED, pointing where thrust pushes) and
// the given yaw.
core::Quat attitude_from_thrust_and_yaw(const core::Vec3& thrust_dir, float yaw);

}  // namespace nnfc::mc_control
