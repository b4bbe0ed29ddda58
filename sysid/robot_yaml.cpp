#include "sysid/robot_yaml.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace nnfc::sysid {
namespace {

// Concatenation by appends (GCC 12's -Wrestrict misfires on chains of operator+ at -O3).
template <class... A>
std::string cat(const A&... a) {
  std::string s;
  (s.append(a), ...);
  return s;
}
std::string num(double v) {  // enough digits to read back what was identified
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  std::string s = b;
  if (s.find_first_of(".en") == std::string::npos) s.append(".0");
  return s;
}
std::string vec(const Eigen::Vector3d& v) { return cat("[", num(v[0]), ", ", num(v[1]), ", ", num(v[2]), "]"); }
std::string imu(const sim::ImuAxisConfig& c) {
  return cat("{rate_hz: ", num(c.rate_hz), ", noise_std: ", num(c.noise_std), ", bias_std: ", num(c.bias_std),
             ", bias_walk_std: ", num(c.bias_walk_std), "}");
}
bool same_model(const sim::MotorConfig& a, const sim::MotorConfig& b) {
  return a.max_thrust == b.max_thrust && a.max_rotor_speed == b.max_rotor_speed &&
         a.time_constant_up == b.time_constant_up && a.time_constant_down == b.time_constant_down &&
         a.thrust_curve_factor == b.thrust_curve_factor && a.torque_coefficient == b.torque_coefficient;
}
std::string model_fields(const sim::MotorConfig& m, const std::string& sep) {
  return cat("max_thrust: ", num(m.max_thrust), sep, "max_rotor_speed: ", num(m.max_rotor_speed), sep,
             "time_constant_up: ", num(m.time_constant_up), sep, "time_constant_down: ", num(m.time_constant_down), sep,
             "thrust_curve_factor: ", num(m.thrust_curve_factor), sep,
             "torque_coefficient: ", num(m.torque_coefficient));
}

}  // namespace

std::string robot_yaml(const sim::RobotConfig& r, const std::vector<std::string>& header) {
  std::string y;
  for (const auto& h : header) y.append(cat("# ", h, "\n"));
  y.append(cat("name: ", r.name, "\n", "mass: ", num(r.mass), "\n", "inertia: ["));
  for (int i = 0; i < 3; ++i) y.append(cat(i ? ", " : "", vec(r.inertia.row(i).transpose())));
  y.append("]\n");
  bool shared = true;
  for (const auto& m : r.motors) shared &= same_model(m, r.motors.front());
  y.append(cat("motor_model:\n  ", model_fields(r.motors.front(), "\n  "), "\n", "motors:\n"));
  for (const auto& m : r.motors) {
    y.append(
        cat("  - {position: ", vec(m.position), ", axis: ", vec(m.axis), ", direction: ", std::to_string(m.direction)));
    if (!shared) y.append(cat(", ", model_fields(m, ", ")));
    y.append("}\n");
  }
  y.append(cat("drag:\n  linear: ", vec(r.drag_linear), "\n  quadratic: ", vec(r.drag_quadratic),
               "\n  angular: ", vec(r.drag_angular), "\n"));
  y.append(cat("ground_contact: {crash_speed: ", num(r.contact.crash_speed),
               ", crash_tilt_deg: ", num(r.contact.crash_tilt * 180.0 / M_PI), "}\n"));
  y.append(cat("gyro: ", imu(r.gyro), "\n", "accel: ", imu(r.accel), "\n"));
  const auto& e = r.estimate;
  y.append(cat("estimate: {rate_hz: ", num(e.rate_hz), ", latency_ms: ", num(e.latency_ms),
               ", position_noise_std: ", num(e.position_noise_std), ", velocity_noise_std: ", num(e.velocity_noise_std),
               ", attitude_noise_std: ", num(e.attitude_noise_std), "}\n"));
  const auto& d = r.disturbance;
  y.append(cat("disturbance: {force_std: ", num(d.force_std), ", torque_std: ", num(d.torque_std),
               ", correlation_time: ", num(d.correlation_time), "}\n"));
  return y;
}

void write_robot_yaml(const sim::RobotConfig& robot, const std::vector<std::string>& header, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot create the robot config");
  f << robot_yaml(robot, header);
  if (!f.flush()) throw std::runtime_error(path + ": write failed");
}

}  // namespace nnfc::sysid
