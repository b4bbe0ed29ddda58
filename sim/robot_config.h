// A multirotor's description, read from configs/robots/*.yaml. Frames (CONVENTIONS.md): body FRD
// (x forward, y right, z down), world NED. Loading is strict: a missing key, an unknown key or a
// non-physical value throws ConfigError naming the file and the key (e.g. "x500.yaml: motors[2].axis: ...").
#pragma once
#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace nnfc::sim {

inline constexpr int kMaxMotors = 8;

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, const std::string& problem)
      : std::runtime_error(file + ": " + key + ": " + problem), file_(std::move(file)), key_(std::move(key)) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_, key_;
};

struct MotorConfig {
  Eigen::Vector3d position{0, 0, 0};  // rotor hub in body FRD, m
  Eigen::Vector3d axis{0, 0, -1};     // unit thrust direction in body FRD; (0,0,-1) = thrust pushes up
  // direction = +1: the rotor's reaction torque on the body is along -axis, i.e. about +z FRD for an
  // upward axis (the propeller spins counter-clockwise seen from above; PX4 quad-X motors 1 and 2).
  // direction = -1: along +axis (clockwise seen from above; quad-X motors 3 and 4).
  // Reaction torque vector = -direction * torque_coefficient * thrust * axis.
  int direction = 1;
  double max_thrust = 0;           // N at normalized command 1 (the per-motor limit)
  double max_rotor_speed = 0;      // rad/s at command 1; thrust = k w^2 with k = max_thrust / max_rotor_speed^2
  double time_constant_up = 0;     // s, first-order lag of rotor speed while it rises
  double time_constant_down = 0;   // s, ... while it falls
  double thrust_curve_factor = 0;  // PX4 THR_MDL_FAC f in [0,1]: thrust = ((1-f) c + f c^2) * max_thrust
  double torque_coefficient = 0;   // c_q, m: |reaction torque| = c_q * thrust
};

struct ImuAxisConfig {       // one 3-axis sensor (gyro: rad/s, accel: m/s^2)
  double rate_hz = 0;        // sample rate
  double noise_std = 0;      // white noise per sample
  double bias_std = 0;       // initial constant bias, drawn per vehicle (per axis)
  double bias_walk_std = 0;  // bias random walk, per sqrt(s)
};

struct EstimateConfig {  // stands in for an EKF fed by motion capture
  double rate_hz = 100;
  double latency_ms = 0;
  double position_noise_std = 0;  // m
  double velocity_noise_std = 0;  // m/s
  double attitude_noise_std = 0;  // rad, small rotation about a random axis
};

struct DisturbanceConfig {      // random external wrench: first-order Gauss-Markov per axis
  double force_std = 0;         // N, stationary std of each world-frame force component
  double torque_std = 0;        // N m, ... of each body-frame torque component
  double correlation_time = 1;  // s
};

struct ContactConfig {
  double crash_speed = 0;  // m/s: touching the ground faster than this is a crash
  double crash_tilt = 0;   // rad: touching the ground more tilted than this is a crash (YAML: crash_tilt_deg)
};

struct RobotConfig {
  std::string name;
  std::string source;                                 // file it was read from (for messages)
  double mass = 0;                                    // kg
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2, body FRD, symmetric positive definite
  std::vector<MotorConfig> motors;       // PX4 order (quad-X: 1 front-right, 2 rear-left, 3 front-left, 4 rear-right)
  Eigen::Vector3d drag_linear{0, 0, 0};  // N/(m/s), body axes: F_b = -c ∘ v_b
  Eigen::Vector3d drag_quadratic{0, 0, 0};  // N/(m/s)^2, body axes: F_b = -c ∘ v_b |v_b|
  Eigen::Vector3d drag_angular{0, 0, 0};    // N m/(rad/s), body axes: tau = -c ∘ omega
  ContactConfig contact;
  ImuAxisConfig gyro, accel;
  EstimateConfig estimate;
  DisturbanceConfig disturbance;
};

// Throws ConfigError (file and key in the message) on any problem, including an unreadable file.
RobotConfig load_robot_config(const std::string& path);
// Same, from YAML text; `source` names it in error messages.
RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source);
// Checks the physical constraints (also run by the loaders); throws ConfigError.
void validate_robot_config(const RobotConfig& robot);

}  // namespace nnfc::sim
