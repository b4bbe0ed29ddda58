// A flight mode as the commander sees it. Modes are registered with Commander::register_mode(); the
// commander only ever talks to this interface, so a new mode (the neural mode is the first) needs no
// change to the commander. A mode declares which classical loops run (ModeFlags, published as
// vehicle_control_mode), may refuse to be entered (entry_check returns the reason), may produce the
// trajectory setpoint itself, and may ask to leave: a failsafe (to position mode, else land, else descend,
// with a reason) or a regular switch (takeoff -> position when it reached its altitude).
#pragma once
#include <stdint.h>

#include "core/params.h"
#include "msg/trajectory_setpoint.h"
#include "msg/vehicle_attitude_setpoint.h"
#include "msg/vehicle_angular_velocity.h"
#include "msg/vehicle_attitude.h"
#include "msg/vehicle_local_position.h"

namespace nnfc::commander {

struct ModeFlags {
  bool control_position = true;
  bool control_velocity = true;
  bool control_attitude = true;
  bool control_rates = true;
  bool control_allocation = true;  // mc_control drives the motors
  bool external_setpoint = false;  // setpoints come from a mission module; the mode publishes none
  bool allow_arming = false;       // may be the mode the vehicle is armed in
  bool needs_position = true;      // refuse entry without a fresh local position

  // A mode whose module drives the motors itself (the neural mode): no classical loop, a mission's
  // setpoints, entered only in flight.
  static constexpr ModeFlags flown_by_module() {
    ModeFlags f;
    f.control_position = f.control_velocity = f.control_attitude = f.control_rates = false;
    f.control_allocation = false;
    f.external_setpoint = true;
    f.allow_arming = false;
    f.needs_position = true;
    return f;
  }
};

// What a mode sees; built by the commander on each run.
struct ModeInputs {
  uint64_t now = 0;         // us
  uint64_t entered_at = 0;  // us, when this mode was entered (0 in entry_check)
  bool armed = false;
  bool landed = true;
  bool local_position_fresh = false, attitude_fresh = false, angular_velocity_fresh = false;
  bool vertical_velocity_fresh = false;  // local_position->vz usable (also dead-reckoned without position)
  const msg::vehicle_local_position_s* local_position = nullptr;
  const msg::vehicle_attitude_s* attitude = nullptr;
  const msg::vehicle_angular_velocity_s* angular_velocity = nullptr;
  // Latest trajectory_setpoint on the bus (ours or a mission's) and whether it is recent (< 0.2 s).
  const msg::trajectory_setpoint_s* setpoint = nullptr;
  bool setpoint_recent = false;
  float home[3] = {0, 0, 0};             // NED position at arming
  float takeoff_altitude = 0;            // m above home, from the last takeoff command
  const core::Params* params = nullptr;  // for modes with parameters of their own
  float hover_thrust = 0.5f;             // normalized collective thrust that holds the airframe's mass
};

struct ModeOutput {
  bool publish_setpoint = false;  // publish `setpoint` (timestamp filled in by the commander)
  msg::trajectory_setpoint_s setpoint{};
  // A mode flying on attitude alone (no position loop: descend) publishes vehicle_attitude_setpoint.
  bool publish_attitude_setpoint = false;
  msg::vehicle_attitude_setpoint_s attitude_setpoint{};
  const char* failsafe_reason = nullptr;  // non-null: leave for position mode (failsafe), logged reason
  const char* next_mode = nullptr;        // non-null: switch to the mode of this name (regular)
};

class FlightMode {
 public:
  virtual const char* name() const = 0;  // unique, at most 15 characters ("position", "neural")
  virtual ModeFlags flags() const = 0;
  // nullptr when the mode may be entered (or armed in) now; otherwise why not, e.g. "no verified model".
  virtual const char* entry_check(const ModeInputs&) const { return nullptr; }
  virtual void on_enter(const ModeInputs&) {}
  virtual void on_exit() {}
  // Called on every commander run while active (at the gyro rate).
  virtual void update(const ModeInputs&, ModeOutput&) {}

 protected:
  ~FlightMode() = default;
};

}  // namespace nnfc::commander
