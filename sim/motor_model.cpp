#include "sim/motor_model.h"

namespace nnfc::sim {

double hover_thrust_per_motor(const RobotConfig& robot, double gravity) {
  double lift = 0;  // upward thrust per newton of each motor
  for (const auto& m : robot.motors) lift += -m.axis.z();
  if (!(lift > 0)) throw ConfigError(robot.source, "motors", "no motor thrusts upward: cannot hover");
  return robot.mass * gravity / lift;
}

double hover_command(const RobotConfig& robot, double gravity, int motor) {
  return thrust_to_command(robot.motors.at(static_cast<size_t>(motor)), hover_thrust_per_motor(robot, gravity));
}

}  // namespace nnfc::sim
