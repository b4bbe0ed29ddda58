// Motor model pieces shared by the simulator, the trainer and the flight stack.
// normalized command c in [0,1] --thrust curve--> commanded thrust --> commanded rotor speed
// w_c = max_rotor_speed * sqrt(curve(c)); the rotor speed w lags w_c (time_constant_up while w < w_c,
// time_constant_down otherwise, solved exactly over each step), and the thrust is k w^2,
// k = max_thrust / max_rotor_speed^2 (times the vehicle's thrust-coefficient scale).
#pragma once
#include <algorithm>
#include <cmath>

#include "sim/robot_config.h"

namespace nnfc::sim {

// Thrust curve (PX4 THR_MDL_FAC form): fraction of max thrust at normalized command c (clamped to [0,1]).
inline double thrust_curve(double f, double c) {
  c = std::clamp(c, 0.0, 1.0);
  return (1.0 - f) * c + f * c * c;
}
// Inverse: the command that gives thrust fraction u (clamped to [0,1]).
inline double inverse_thrust_curve(double f, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (f < 1e-9 || u <= 0.0) return u;
  const double b = 1.0 - f;
  // Root of f c^2 + b c - u = 0 written without cancellation for small f.
  return std::clamp(2.0 * u / (b + std::sqrt(b * b + 4.0 * f * u)), 0.0, 1.0);
}
// Newtons <-> normalized command for one motor, through its nominal thrust curve; clamped to [0,1].
inline double thrust_to_command(const MotorConfig& m, double newtons) {
  return inverse_thrust_curve(m.thrust_curve_factor, newtons / m.max_thrust);
}
inline double command_to_thrust(const MotorConfig& m, double command) {
  return thrust_curve(m.thrust_curve_factor, command) * m.max_thrust;
}
inline double thrust_coefficient(const MotorConfig& m) {
  return m.max_thrust / (m.max_rotor_speed * m.max_rotor_speed);
}

// Equal thrust per motor that holds the vehicle still when level: m g / sum_j(-axis_j.z).
double hover_thrust_per_motor(const RobotConfig& robot, double gravity);
// The normalized command of motor `motor` for hover_thrust_per_motor().
double hover_command(const RobotConfig& robot, double gravity, int motor = 0);

}  // namespace nnfc::sim
