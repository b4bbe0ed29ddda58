// Motor model pieces shared by the simulator, the trainer and the flight stack.
// normalized command c in [0,1] --thrust curve (core/thrust_curve.h)--> commanded thrust --> commanded rotor speed
// w_c = max_rotor_speed * sqrt(curve(c)); the rotor speed w lags w_c (time_constant_up while w < w_c,
// time_constant_down otherwise, solved exactly over each step), and the thrust is k w^2,
// k = max_thrust / max_rotor_speed^2 (times the vehicle's thrust-coefficient scale).
#pragma once
#include <algorithm>
#include <cmath>

#include "core/thrust_curve.h"
#include "sim/robot_config.h"

namespace nnfc::sim {

// Newtons <-> normalized command for one motor, through its nominal thrust curve (core/thrust_curve.h, the
// project's one curve, in double here); clamped to [0,1].
inline double thrust_to_command(const MotorConfig& m, double newtons) {
  return core::thrust_to_command(newtons, m.max_thrust, m.thrust_curve_factor);
}
inline double command_to_thrust(const MotorConfig& m, double command) {
  return core::command_to_thrust_fraction(command, m.thrust_curve_factor) * m.max_thrust;
}
inline double thrust_coefficient(const MotorConfig& m) {
  return m.max_thrust / (m.max_rotor_speed * m.max_rotor_speed);
}

// Equal thrust per motor that holds the vehicle still when level: m g / sum_j(-axis_j.z).
double hover_thrust_per_motor(const RobotConfig& robot, double gravity);
// The normalized command of motor `motor` for hover_thrust_per_motor().
double hover_command(const RobotConfig& robot, double gravity, int motor = 0);

}  // namespace nnfc::sim
