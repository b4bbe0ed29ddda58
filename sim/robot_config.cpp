// Strict YAML loading of robot configs: every key required, unknown keys rejected, physics checked.
#include "sim/robot_config.h"

#include "sim/config_file.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

namespace nnfc::sim {
namespace {

// Reads one file; every error names `file` and the dotted key path.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw ConfigError(file_, key, problem);
  }

  void expect_map(const YAML::Node& n, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!n.IsMap()) fail(key.empty() ? "(top level)" : key, "expected a mapping");
    const std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) fail(key.empty() ? "(top level)" : key, "keys must be plain names");
      const std::string k = kv.first.Scalar();
      if (!ok.count(k)) fail(join(key, k), "unknown key");
    }
  }
  YAML::Node child(const YAML::Node& n, const std::string& key, const char* name) const {
    const YAML::Node c = n[name];
    if (!c) fail(join(key, name), "missing key");
    return c;
  }
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "expected a number");
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(key, "must be finite");
    return v;
  }
  double number(const YAML::Node& n, const std::string& key, const char* name) const {
    return number(child(n, key, name), join(key, name));
  }
  double positive(const YAML::Node& n, const std::string& key, const char* name) const {
    const double v = number(n, key, name);
    if (!(v > 0)) fail(join(key, name), "must be > 0 (got " + fmt(v) + ")");
    return v;
  }
  double non_negative(const YAML::Node& n, const std::string& key, const char* name) const {
    const double v = number(n, key, name);
    if (v < 0) fail(join(key, name), "must be >= 0 (got " + fmt(v) + ")");
    return v;
  }
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key, const char* name) const {
    const YAML::Node c = child(n, key, name);
    const std::string k = join(key, name);
    if (!c.IsSequence() || c.size() != 3) fail(k, "expected a list of 3 numbers");
    return {number(c[0], k + "[0]"), number(c[1], k + "[1]"), number(c[2], k + "[2]")};
  }
  std::string text(const YAML::Node& n, const std::string& key, const char* name) const {
    const YAML::Node c = child(n, key, name);
    if (!c.IsScalar()) fail(join(key, name), "expected a string");
    return c.Scalar();
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

constexpr std::initializer_list<const char*> kMotorModelKeys = {"max_thrust",          "max_rotor_speed",
                                                                "time_constant_up",    "time_constant_down",
                                                                "thrust_curve_factor", "torque_coefficient"};

// Motor parameters: from `n` where present, else from `defaults` (the motor_model block).
void read_motor_params(const Reader& r, const YAML::Node& n, const std::string& key, const MotorConfig* defaults,
                       MotorConfig& m) {
  auto get = [&](const char* name, double fallback, bool has_fallback) {
    if (!n[name] && has_fallback) return fallback;
    return r.number(n, key, name);
  };
  const bool d = defaults != nullptr;
  m.max_thrust = get("max_thrust", d ? defaults->max_thrust : 0, d);
  m.max_rotor_speed = get("max_rotor_speed", d ? defaults->max_rotor_speed : 0, d);
  m.time_constant_up = get("time_constant_up", d ? defaults->time_constant_up : 0, d);
  m.time_constant_down = get("time_constant_down", d ? defaults->time_constant_down : 0, d);
  m.thrust_curve_factor = get("thrust_curve_factor", d ? defaults->thrust_curve_factor : 0, d);
  m.torque_coefficient = get("torque_coefficient", d ? defaults->torque_coefficient : 0, d);
}

void read_imu_axis(const Reader& r, const YAML::Node& root, const char* name, ImuAxisConfig& c) {
  const YAML::Node n = r.child(root, "", name);
  r.expect_map(n, name, {"rate_hz", "noise_std", "bias_std", "bias_walk_std"});
  c.rate_hz = r.positive(n, name, "rate_hz");
  c.noise_std = r.non_negative(n, name, "noise_std");
  c.bias_std = r.non_negative(n, name, "bias_std");
  c.bias_walk_std = r.non_negative(n, name, "bias_walk_std");
}

void check_motor_params(const Reader& r, const MotorConfig& m, const std::string& k) {
  if (!(m.max_thrust > 0)) r.fail(k + ".max_thrust", "must be > 0");
  if (!(m.max_rotor_speed > 0)) r.fail(k + ".max_rotor_speed", "must be > 0");
  if (!(m.time_constant_up > 0)) r.fail(k + ".time_constant_up", "must be > 0");
  if (!(m.time_constant_down > 0)) r.fail(k + ".time_constant_down", "must be > 0");
  if (!(m.thrust_curve_factor >= 0 && m.thrust_curve_factor <= 1))
    r.fail(k + ".thrust_curve_factor", "must be in [0, 1]");
  if (!(m.torque_coefficient >= 0)) r.fail(k + ".torque_coefficient", "must be >= 0");
}

}  // namespace

void validate_robot_config(const RobotConfig& rc) {
  const Reader r(rc.source);
  if (!(rc.mass > 0) || !std::isfinite(rc.mass)) r.fail("mass", "must be > 0");
  if (!rc.inertia.allFinite()) r.fail("inertia", "must be finite");
  if ((rc.inertia - rc.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * rc.inertia.cwiseAbs().maxCoeff())
    r.fail("inertia", "must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(rc.inertia);
  if (!(eig.eigenvalues().minCoeff() > 0)) r.fail("inertia", "must be positive definite");
  if (rc.motors.empty()) r.fail("motors", "no motors");
  if (rc.motors.size() > static_cast<size_t>(kMaxMotors))
    r.fail("motors", "at most " + std::to_string(kMaxMotors) + " motors");
  for (size_t j = 0; j < rc.motors.size(); ++j) {
    const MotorConfig& m = rc.motors[j];
    const std::string k = "motors[" + std::to_string(j) + "]";
    if (!m.position.allFinite()) r.fail(k + ".position", "must be finite");
    if (!m.axis.allFinite() || std::abs(m.axis.norm() - 1.0) > 1e-6) r.fail(k + ".axis", "must be a unit vector");
    if (m.direction != 1 && m.direction != -1) r.fail(k + ".direction", "must be 1 or -1");
    check_motor_params(r, m, k);
  }
  for (int a = 0; a < 3; ++a) {
    if (!(rc.drag_linear[a] >= 0)) r.fail("drag.linear", "must be >= 0");
    if (!(rc.drag_quadratic[a] >= 0)) r.fail("drag.quadratic", "must be >= 0");
    if (!(rc.drag_angular[a] >= 0)) r.fail("drag.angular", "must be >= 0");
  }
  if (!(rc.contact.crash_speed > 0)) r.fail("ground_contact.crash_speed", "must be > 0");
  if (!(rc.contact.crash_tilt > 0)) r.fail("ground_contact.crash_tilt_deg", "must be > 0");
  if (!(rc.gyro.rate_hz > 0)) r.fail("gyro.rate_hz", "must be > 0");
  if (!(rc.accel.rate_hz > 0)) r.fail("accel.rate_hz", "must be > 0");
  if (!(rc.estimate.rate_hz > 0)) r.fail("estimate.rate_hz", "must be > 0");
  if (!(rc.disturbance.correlation_time > 0)) r.fail("disturbance.correlation_time", "must be > 0");
}

namespace {
RobotConfig read_robot(const Reader& r, const YAML::Node& root, const std::string& source) {
  r.expect_map(root, "",
               {"name", "mass", "inertia", "motor_model", "motors", "drag", "ground_contact", "gyro", "accel",
                "estimate", "disturbance"});
  RobotConfig rc;
  rc.source = source;
  rc.name = r.text(root, "", "name");
  rc.mass = r.positive(root, "", "mass");

  const YAML::Node in = r.child(root, "", "inertia");
  if (!in.IsSequence() || in.size() != 3) r.fail("inertia", "expected 3 rows of 3 numbers");
  for (int i = 0; i < 3; ++i) {
    const std::string k = "inertia[" + std::to_string(i) + "]";
    if (!in[i].IsSequence() || in[i].size() != 3) r.fail(k, "expected a row of 3 numbers");
    for (int j = 0; j < 3; ++j) rc.inertia(i, j) = r.number(in[i][j], k + "[" + std::to_string(j) + "]");
  }

  const YAML::Node mm = r.child(root, "", "motor_model");
  r.expect_map(mm, "motor_model", kMotorModelKeys);
  MotorConfig defaults;
  read_motor_params(r, mm, "motor_model", nullptr, defaults);
  check_motor_params(r, defaults, "motor_model");

  const YAML::Node motors = r.child(root, "", "motors");
  if (!motors.IsSequence()) r.fail("motors", "expected a list");
  for (size_t j = 0; j < motors.size(); ++j) {
    const std::string k = "motors[" + std::to_string(j) + "]";
    const YAML::Node n = motors[j];
    r.expect_map(n, k,
                 {"position", "axis", "direction", "max_thrust", "max_rotor_speed", "time_constant_up",
                  "time_constant_down", "thrust_curve_factor", "torque_coefficient"});
    MotorConfig m;
    m.position = r.vec3(n, k, "position");
    m.axis = r.vec3(n, k, "axis");
    const double dir = r.number(n, k, "direction");
    if (dir != 1.0 && dir != -1.0) r.fail(k + ".direction", "must be 1 or -1");
    m.direction = static_cast<int>(dir);
    read_motor_params(r, n, k, &defaults, m);
    rc.motors.push_back(m);
  }

  const YAML::Node drag = r.child(root, "", "drag");
  r.expect_map(drag, "drag", {"linear", "quadratic", "angular"});
  rc.drag_linear = r.vec3(drag, "drag", "linear");
  rc.drag_quadratic = r.vec3(drag, "drag", "quadratic");
  rc.drag_angular = r.vec3(drag, "drag", "angular");

  const YAML::Node gc = r.child(root, "", "ground_contact");
  r.expect_map(gc, "ground_contact", {"crash_speed", "crash_tilt_deg"});
  rc.contact.crash_speed = r.positive(gc, "ground_contact", "crash_speed");
  rc.contact.crash_tilt = r.positive(gc, "ground_contact", "crash_tilt_deg") * M_PI / 180.0;

  read_imu_axis(r, root, "gyro", rc.gyro);
  read_imu_axis(r, root, "accel", rc.accel);

  const YAML::Node est = r.child(root, "", "estimate");
  r.expect_map(est, "estimate",
               {"rate_hz", "latency_ms", "position_noise_std", "velocity_noise_std", "attitude_noise_std"});
  rc.estimate.rate_hz = r.positive(est, "estimate", "rate_hz");
  rc.estimate.latency_ms = r.non_negative(est, "estimate", "latency_ms");
  rc.estimate.position_noise_std = r.non_negative(est, "estimate", "position_noise_std");
  rc.estimate.velocity_noise_std = r.non_negative(est, "estimate", "velocity_noise_std");
  rc.estimate.attitude_noise_std = r.non_negative(est, "estimate", "attitude_noise_std");

  const YAML::Node dist = r.child(root, "", "disturbance");
  r.expect_map(dist, "disturbance", {"force_std", "torque_std", "correlation_time"});
  rc.disturbance.force_std = r.non_negative(dist, "disturbance", "force_std");
  rc.disturbance.torque_std = r.non_negative(dist, "disturbance", "torque_std");
  rc.disturbance.correlation_time = r.positive(dist, "disturbance", "correlation_time");

  validate_robot_config(rc);
  return rc;
}

}  // namespace

// yaml-cpp recurses once per nesting level: refuse absurd flow nesting before it can exhaust the stack.
static void check_nesting(const Reader& r, const std::string& text) {
  int depth = 0;
  for (char ch : text) {
    if (ch == '[' || ch == '{') ++depth;
    if (ch == ']' || ch == '}') --depth;
    if (depth > 64) r.fail("(yaml)", "nested more than 64 levels deep");
  }
}

RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source) {
  const Reader r(source);
  check_nesting(r, yaml_text);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    r.fail("(yaml)", "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  try {
    return read_robot(r, root, source);
  } catch (const YAML::Exception& e) {  // anything the checks above did not foresee, still with the file named
    r.fail("(yaml)", e.what());
  }
}

RobotConfig load_robot_config(const std::string& path) {
  std::string text;
  try {
    text = read_config_file(path, "robot config");
  } catch (const std::runtime_error& e) {
    // "PATH: robot config file: PROBLEM" from the reader: keep its key and problem as they are.
    const std::string rest = std::string(e.what()).substr(path.size() + 2);
    const auto colon = rest.find(": ");
    throw ConfigError(path, rest.substr(0, colon), colon == std::string::npos ? rest : rest.substr(colon + 2));
  }
  return parse_robot_config(text, path);
}

}  // namespace nnfc::sim
