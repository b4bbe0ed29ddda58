#include "sitl/param_file.h"

#include "sim/config_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace nnfc::sitl {

void set_param_or_throw(core::Params& params, const std::string& name, float value, const std::string& where) {
  core::ParamResult r = params.set(name.c_str(), value);
  if (r == core::ParamResult::Ok) return;
  std::ostringstream os;
  os << where << ": " << name << " = " << value << " refused: " << core::to_string(r);
  int i = params.find(name.c_str());
  if (r == core::ParamResult::OutOfRange && i >= 0)
    os << " (allowed " << params.def(i).min << " .. " << params.def(i).max << ")";
  throw std::runtime_error(os.str());
}

std::vector<VehicleParam> vehicle_params(const sim::RobotConfig& robot) {
  std::vector<VehicleParam> v;
  if (!robot.motors.empty()) {
    const double f = robot.motors.front().thrust_curve_factor;
    double tau = 0;  // the hover thrust estimator's motor lag: the mean of the rise and fall time constants
    for (const auto& m : robot.motors) {
      if (m.thrust_curve_factor != f)
        throw std::runtime_error(robot.source +
                                 ": motors: thrust_curve_factor differs between motors; the firmware "
                                 "has one THR_MDL_FAC");
      tau += 0.5 * (m.time_constant_up + m.time_constant_down);
    }
    v.push_back({"THR_MDL_FAC", static_cast<float>(f), "motor_model.thrust_curve_factor"});
    v.push_back({"HTE_MOT_TAU", static_cast<float>(tau / robot.motors.size()), "motor_model.time_constant_up/down"});
  }
  if (robot.gyro.rate_hz > 0)
    v.push_back({"IMU_GYRO_RATEMAX", static_cast<float>(std::lround(robot.gyro.rate_hz)), "gyro.rate_hz"});
  return v;
}

void apply_vehicle_params(const sim::RobotConfig& robot, core::Params& params) {
  for (const auto& p : vehicle_params(robot))
    if (params.find(p.name.c_str()) >= 0)
      set_param_or_throw(params, p.name, p.value, robot.source + ": " + p.robot_key);
}

std::vector<std::pair<std::string, float>> load_param_file(const std::string& path, core::Params& params,
                                                           const sim::RobotConfig* robot) {
  const std::vector<VehicleParam> vehicle = robot ? vehicle_params(*robot) : std::vector<VehicleParam>{};
  YAML::Node root;
  const std::string text = sim::read_config_file(path, "parameter", /*allow_empty=*/true);  // tuning may be empty
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": cannot read parameter file: " + e.what());
  }
  std::vector<std::pair<std::string, float>> applied;
  if (root.IsNull()) return applied;
  if (!root.IsMap()) throw std::runtime_error(path + ": a parameter file is a map NAME: value");
  for (const auto& kv : root) {
    const std::string name = kv.first.as<std::string>();
    float v;
    try {
      v = kv.second.as<float>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(path + ": " + name + ": not a number");
    }
    for (const auto& p : vehicle)
      if (p.name == name && std::fabs(v - p.value) > 1e-6f * std::max(1.f, std::fabs(p.value))) {
        std::ostringstream os;
        os << path << ": " << name << " = " << v << " contradicts the robot file " << robot->source << " ("
           << p.robot_key << " gives " << p.value << "); vehicle parameters come from the robot file";
        throw std::runtime_error(os.str());
      }
    set_param_or_throw(params, name, v, path);
    applied.emplace_back(name, v);
  }
  return applied;
}

void apply_param_override(const std::string& a, core::Params& params, const std::string& origin) {
  auto eq = a.find('=');
  if (eq == std::string::npos || eq == 0) throw std::runtime_error(origin + ": expected NAME=VALUE, got '" + a + "'");
  std::string name = a.substr(0, eq), value = a.substr(eq + 1);
  char* end = nullptr;
  float v = std::strtof(value.c_str(), &end);
  if (value.empty() || *end != '\0')
    throw std::runtime_error(origin + ": " + name + ": '" + value + "' is not a number");
  set_param_or_throw(params, name, v, origin);
}

std::string default_param_file(const std::string& robot_path, const std::string& robot_name) {
  namespace fs = std::filesystem;
  fs::path p = fs::path(robot_path).parent_path().parent_path() / "params" / (robot_name + ".yaml");
  return fs::exists(p) ? p.string() : std::string();
}

}  // namespace nnfc::sitl
