#pragma once
#include <string>

#include "sim/robot_config.h"

namespace nnfc::sim::test {

inline std::string robot_path(const std::string& name) {
  return std::string(NNFC_SOURCE_DIR) + "/configs/robots/" + name + ".yaml";
}

// The config with drag, sensor noise and disturbances removed: the ideal rigid body the physics tests check.
inline RobotConfig ideal(const std::string& name) {
  RobotConfig r = load_robot_config(robot_path(name));
  r.drag_linear.setZero();
  r.drag_quadratic.setZero();
  r.drag_angular.setZero();
  r.disturbance.force_std = r.disturbance.torque_std = 0;
  return r;
}

}  // namespace nnfc::sim::test
