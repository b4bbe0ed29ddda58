// Writes a robot config in the configs/robots format (what sim::load_robot_config reads back).
#pragma once
#include <string>
#include <vector>

#include "sim/robot_config.h"

namespace nnfc::sysid {

// `header`: comment lines put at the top (without the leading "# "). Motors that share every motor-model
// value are written with one motor_model block. Throws std::runtime_error if the file cannot be written.
std::string robot_yaml(const sim::RobotConfig& robot, const std::vector<std::string>& header);
void write_robot_yaml(const sim::RobotConfig& robot, const std::vector<std::string>& header, const std::string& path);

}  // namespace nnfc::sysid
