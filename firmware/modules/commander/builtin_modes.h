// The commander's own flight modes: position (hold), takeoff, land, offboard (track a mission's setpoints
// with the classical cascade), descend (the failsafe without a position estimate). Registered by
// Commander::init() in this order (ids 0..4).
#pragma once
#include "modules/commander/commander_params.h"
#include "modules/commander/flight_mode.h"

namespace nnfc::commander {

// Holds a position: the recent setpoint it took over from (what the previous mode was flying to), or
// where the vehicle is. The failsafe target.
class PositionMode final : public FlightMode {
 public:
  const char* name() const override { return "position"; }
  ModeFlags flags() const override {
    ModeFlags f;
    f.allow_arming = true;
    return f;
  }
  void on_enter(const ModeInputs& in) override;
  void update(const ModeInputs& in, ModeOutput& out) override;

 private:
  float hold_[3] = {0, 0, 0};
  float yaw_ = 0;
};

// Climbs straight up from where it started to takeoff_altitude above home at MPC_TKO_SPEED, then
// hands over to position mode.
class TakeoffMode final : public FlightMode {
 public:
  explicit TakeoffMode(const Settings& settings) : settings_(settings) {}
  const char* name() const override { return "takeoff"; }
  ModeFlags flags() const override {
    ModeFlags f;
    f.allow_arming = true;
    return f;
  }
  void on_enter(const ModeInputs& in) override;
  void update(const ModeInputs& in, ModeOutput& out) override;

 private:
  const Settings& settings_;
  float xy_[2] = {0, 0}, z_start_ = 0, z_target_ = 0, yaw_ = 0;
};

// Descends at MPC_LAND_SPEED holding the horizontal position where it was entered. The commander's
// land detector ends it (disarm after COM_DISARM_LAND).
class LandMode final : public FlightMode {
 public:
  explicit LandMode(const Settings& settings) : settings_(settings) {}
  const char* name() const override { return "land"; }
  ModeFlags flags() const override { return ModeFlags{}; }
  void on_enter(const ModeInputs& in) override;
  void update(const ModeInputs& in, ModeOutput& out) override;

 private:
  const Settings& settings_;
  float xy_[2] = {0, 0}, yaw_ = 0;
};

// Tracks the trajectory_setpoint a mission module publishes (setpoint_square) with the cascade; holds
// where it was entered until the first one comes; failsafe when they stop for COM_OF_LOSS_T.
class OffboardMode final : public FlightMode {
 public:
  explicit OffboardMode(const Settings& settings) : settings_(settings) {}
  const char* name() const override { return "offboard"; }
  ModeFlags flags() const override {
    ModeFlags f;
    f.external_setpoint = true;
    return f;
  }
  void update(const ModeInputs& in, ModeOutput& out) override;

 private:
  const Settings& settings_;
};

// The failsafe when the position estimate is gone (PX4's Descend): level attitude at the heading it was
// entered with, collective thrust from the hover thrust and the vertical velocity (dead-reckoned by the
// estimator) descending at MPC_LAND_SPEED, an integral term carrying the hover-thrust error; open loop
// from 85% of hover thrust, easing to 50%, once no vertical velocity is left. Needs no position: the mode of last
// resort. On the ground the integral pushes the thrust down, so the land detector ends it as it ends land mode.
class DescendMode final : public FlightMode {
 public:
  explicit DescendMode(const Settings& settings) : settings_(settings) {}
  const char* name() const override { return "descend"; }
  ModeFlags flags() const override {
    ModeFlags f;
    f.control_position = f.control_velocity = false;
    f.needs_position = false;
    return f;
  }
  void on_enter(const ModeInputs& in) override;
  void update(const ModeInputs& in, ModeOutput& out) override;

  // Vertical velocity loop: error -> downward acceleration (damping 1.15, 1.7 rad/s). On the ground the
  // integral brings the thrust under the land detector's 0.6 x hover within about 0.5 s.
  static constexpr float kVelocityGain = 4.f;      // 1/s
  static constexpr float kIntegralGain = 3.f;      // 1/s^2
  static constexpr float kOpenLoopThrust = 0.85f;  // of hover thrust, without a vertical velocity,
  static constexpr float kOpenLoopEase = 0.05f;    // less by this per second, down to 0.5

 private:
  const Settings& settings_;
  float yaw_ = 0, integral_ = 0;  // integral_: m/s, the velocity error integrated
  uint64_t last_ = 0, open_loop_since_ = 0;
};

}  // namespace nnfc::commander
