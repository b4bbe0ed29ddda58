// System identification of a multirotor from one flight (issue 15): the motor model (max thrust per motor,
// thrust curve factor, time constants up and down), inertia per axis, yaw torque coefficient and linear
// drag, each with a bootstrap uncertainty, or the reason it could not be identified. Method: sysid/README.md.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/robot_config.h"
#include "sysid/flight_data.h"

namespace nnfc::sysid {

struct SysidOptions {
  double mass = 0;              // kg, as weighed (the one scale identification cannot see)
  double cutoff_hz = 0;         // zero-phase low-pass on both sides of each fit; 0: min(30 Hz, 0.15 x grid rate)
  double block_s = 0.5;         // bootstrap block length (the residuals are correlated over the filter's span)
  int bootstrap = 200;          // replicates
  double min_airborne_s = 2.0;  // less is refused as nothing to identify
  uint64_t seed = 1;
};

struct Estimate {
  std::string key;  // robot config key, e.g. "motor_model.max_thrust", "inertia[0][0]"
  std::string unit;
  double value = 0;   // written to the config: identified, or the base value
  double std = 0;     // 1-sigma bootstrap spread of the identified value (0 when not identified)
  double fitted = 0;  // what the fit gave, even when rejected (NaN if it never ran)
  double base = 0;
  bool identified = false;
  std::string note;  // why not identified, or how it was derived
};

struct SysidResult {
  sim::RobotConfig robot;  // the base with the identified values in place, mass as given
  std::vector<Estimate> estimates;
  std::vector<std::string> sources;  // which topics each signal came from
  double airborne_s = 0;
  double cutoff_hz = 0;
  int blocks = 0;
};

// Throws std::invalid_argument for bad options (mass <= 0), std::runtime_error naming the log when it
// holds nothing to identify from (no airborne stretch, no accelerometer, ...).
SysidResult identify(const FlightData& data, const sim::RobotConfig& base, const SysidOptions& options);

}  // namespace nnfc::sysid
