// A flight log on one uniform time grid, in nnfc's frames (body FRD, world NED) and units: what
// identification needs, taken from whichever topics the log has (see load_flight).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ulog/ulog_reader.h"

namespace nnfc::sysid {

struct FlightDataOptions {
  int motors = 4;              // the base robot's motor count
  std::vector<int> channels;   // 0-based output slots of the motors; empty: the first `motors`
  double min_height_m = 0.3;   // airborne without a land detector: this far above the take-off point
  double trim_s = 0.5;         // dropped at each end of an airborne stretch (take-off, landing)
  double min_segment_s = 1.0;  // shorter airborne stretches are not used
};

struct FlightData {
  std::string source;                        // the file, for messages
  double dt = 0;                             // grid step, s
  std::vector<double> t;                     // s since the log's start
  std::vector<std::vector<double>> command;  // [motor][k], normalized, zero-order hold of the log
  std::vector<Eigen::Vector3d> gyro;         // rad/s, body FRD
  std::vector<Eigen::Vector3d> accel;        // m/s^2 specific force, body FRD
  std::vector<Eigen::Quaterniond> attitude;  // body FRD -> world NED
  std::vector<Eigen::Vector3d> velocity;     // m/s, world NED
  std::vector<bool> use;                     // airborne, trimmed: the samples identification uses
  bool has_accel = false, has_attitude = false, has_velocity = false;
  double command_rate_hz = 0, gyro_rate_hz = 0, accel_rate_hz = 0;
  double airborne_s = 0;             // time in `use`
  std::vector<std::string> sources;  // one line per signal: which topic it came from
  size_t size() const { return t.size(); }
};

// Throws std::runtime_error naming the file and what is missing (no motor commands, no gyro, ...).
FlightData load_flight(const ulog::Log& log, const std::string& source, const FlightDataOptions& options);

}  // namespace nnfc::sysid
