// The square flight, as `nnfc fly` runs it: arm, take off to 1 m (takeoff mode), hold, switch to the
// flight mode that flies the square ("offboard" = the classical cascade; "neural" once registered),
// start the mission (setpoint_square), wait until it is done (6T), switch back to position mode, land,
// wait for the auto-disarm. Records the flight and scores it.
#pragma once
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "metrics/actuation.h"
#include "sitl/sitl.h"

namespace nnfc::sitl {

struct SquareFlightOptions {
  std::string flight_mode = "offboard";  // mode the square is flown in
  float takeoff_altitude = 1.f;          // m
  double hover_before = 2.0;             // s in position mode after the takeoff, before the square
  double record_interval = 0.005;        // s between recorded samples
  double hold_window = 2.0;              // s at the end of each segment scored as holding still
};

struct FlightSample {
  double t = 0;
  std::array<float, 3> position{}, velocity{}, angular_velocity{}, setpoint{};
  std::array<float, 4> attitude{};  // w x y z
  std::array<float, 8> motors{};
  int nav_state = 0;
  int mission_segment = -1;  // -1 when the mission is not running
  bool armed = false;
};

struct SquareSummary {
  bool completed = false;  // every step happened and the vehicle disarmed on the ground
  std::string failure;     // what went wrong otherwise
  bool scored = false;     // the mission ran to its end and was scored (else the figures below do not exist)
  bool crashed = false;
  int failsafes = 0;                         // failsafe switches seen
  std::vector<std::string> failsafe_events;  // each of them: "12.34 s -> descend: local position lost"

  double rmse = 0;       // m, 3D position error against the mission's setpoint, over the square (6T)
  double max_error = 0;  // m, same span
  std::array<double, 5>
      reach_time{};  // s from each segment's start (corners 1-4, back at start) to within 10 cm; -1 never
  std::array<double, 5> overshoot{};  // m past each target along the direction of travel
  double max_overshoot = 0;
  double hover_error = 0;     // m RMS, first segment (hold at the start point), after its first second
  bool figure_eight = false;  // the mission was the figure-eight (no corners: reach times and overshoot unused)
  std::vector<double> heading_error_deg;  // per segment: mean |yaw - setpoint yaw| over its last 2 s
  // The estimator's hover thrust estimate when the mission finished (thrust delivered per modelled newton;
  // 1/1.2 with mass x1.2), and whether it was valid; NaN if the board never published one.
  double thrust_ratio = NAN;
  bool thrust_ratio_valid = false;
  double flight_time = 0;      // s simulated
  double wall_time = 0;        // s
  double realtime_factor = 0;  // simulated / wall
  // Motor commands over the square, at the rate they were issued (every actuator_motors publish); hold
  // windows: the last 2 s of each of the 6 segments, when the vehicle should sit still at its setpoint.
  metrics::ActuationQuality actuation;
};

struct SquareFlight {
  SquareSummary summary;
  std::vector<FlightSample> samples;
  std::vector<std::string> mode_names;  // by nav_state
  metrics::CommandSeries commands;      // every actuator_motors publish during the square
  std::vector<double> command_times;    // s from the square's start
};

SquareFlight fly_square(Sitl& sitl, const SquareFlightOptions& options);

// CSV of the samples (header line, one row per sample).
void write_flight_csv(const SquareFlight& flight, const std::string& path);

// The square flown several times (seeds, `nnfc robustness`): a failed flight (not completed) counts as
// failed, never as a zero in the figures; means over the finished flights, overshoot and worst hold std
// their worst; a figure over no finished flight is NaN (n/a).
struct SquareStats {
  int flights = 0, finished = 0, failed = 0, failsafes = 0, crashes = 0;
  std::string failure;  // the first failed flight's reason
  double rmse = NAN, overshoot = NAN, hover = NAN, hold_std = NAN, hold_std_worst = NAN, change = NAN, smooth = NAN;
  double saturated =
      NAN;  // mean over the finished flights of the fraction of steps with a motor at the floor or ceiling
  double max_change = NAN;  // the worst one-step change of any motor command over the finished flights
};
SquareStats square_stats(const std::vector<SquareSummary>& flights);

}  // namespace nnfc::sitl
