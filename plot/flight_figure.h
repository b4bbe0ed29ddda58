// The flight figure (as the paper's): x, y, z against their setpoints, velocities, and motor commands
// over time, with the intervals where the neural mode was active shaded. Several flights overlay in one
// figure (e.g. classical against neural): each flight its own line style, each flight's neural intervals
// their own tint.
#pragma once
#include <string>
#include <vector>

#include "plot/figure.h"
#include "ulog/ulog_reader.h"

namespace nnfc::plot {

struct FlightLog {
  std::string label;  // e.g. the file name
  const ulog::Log* log;
};

// Intervals [t0, t1] in seconds since the log's start where vehicle_status.nav_state_name == mode_name.
std::vector<std::pair<double, double>> mode_intervals(const ulog::Log& log, const std::string& mode_name);

// Throws std::runtime_error if a log lacks vehicle_local_position (the one topic the figure cannot do without).
// motor_note (e.g. the flight's actuation-quality figures) is appended to the motor panel's title.
Figure flight_figure(const std::vector<FlightLog>& flights, const std::string& motor_note = {});
// Appended by flight_figure() where the logs hold them: roll/pitch/yaw from vehicle_attitude and the body
// rates (vehicle_angular_velocity, else PX4's older vehicle_attitude rates or sensor_combined's gyro).
void add_attitude_panels(Figure& fig, const std::vector<FlightLog>& flights);

}  // namespace nnfc::plot
