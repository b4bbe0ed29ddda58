// The simulator driven by a log's motor commands (sysid's check): from the logged state at the start
// of each window (the vehicle is open-loop unstable, so windows are short), the robot config flies the
// logged commands; its body rates and vertical specific force are compared with the log's.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "plot/figure.h"
#include "sim/robot_config.h"
#include "sysid/flight_data.h"

namespace nnfc::sysid {

struct Replay {
  std::vector<double> t;                  // s since the log's start, the used samples
  std::vector<Eigen::Vector3d> rate_log;  // rad/s, low-passed at the fits' cutoff
  std::vector<Eigen::Vector3d> rate_sim;  // rad/s
  std::vector<double> fz_log, fz_sim;     // body z specific force, m/s^2 (low-passed log)
  std::vector<bool> window_start;         // the simulator was reset to the log here
  Eigen::Vector3d rate_rms{0, 0, 0};      // rad/s, per axis
  double fz_rms = 0;                      // m/s^2
};

Replay replay(const FlightData& data, const sim::RobotConfig& robot, double window_s, double cutoff_hz);

// Logged against simulated: body rates and vertical specific force, an excerpt of up to `excerpt_s`
// seconds from the longest airborne stretch; `others` (e.g. the base config) drawn dashed.
plot::Figure replay_figure(const std::string& title, const Replay& identified, const Replay& base, double excerpt_s);

}  // namespace nnfc::sysid
