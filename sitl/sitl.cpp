#include "sitl/sitl.h"

#include "sim/motor_model.h"
#include "sitl/param_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace nnfc::sitl {

core::Airframe airframe_from_robot(const sim::RobotConfig& robot) {
  core::Airframe a;
  if (robot.motors.size() > static_cast<size_t>(core::Airframe::kMaxMotors))
    throw std::runtime_error(robot.source + ": motors: the firmware supports at most 8");
  a.num_motors = static_cast<int>(robot.motors.size());
  for (int j = 0; j < a.num_motors; ++j) {
    const auto& m = robot.motors[j];
    auto& o = a.motors[j];
    for (int i = 0; i < 3; ++i) {
      o.position[i] = static_cast<float>(m.position[i]);
      o.axis[i] = static_cast<float>(m.axis[i]);
    }
    // sim: reaction torque = -direction * c_q * T * axis; firmware (PX4 CA_ROTORn_KM): -km * T * axis.
    o.km = static_cast<float>(m.direction * m.torque_coefficient);
    o.max_thrust = static_cast<float>(m.max_thrust);
  }
  a.mass = static_cast<float>(robot.mass);
  for (int i = 0; i < 3; ++i) a.inertia[i] = static_cast<float>(robot.inertia(i, i));
  return a;
}

namespace {
sim::SimOptions sim_options(const sim::RobotConfig& robot, const SitlOptions& o) {
  sim::SimOptions s;
  double gyro_rate = robot.gyro.rate_hz > 0 ? robot.gyro.rate_hz : 650.0;
  s.dt = o.sim_dt > 0 ? o.sim_dt : 0.5 / gyro_rate;
  s.integrator = o.integrator;
  s.disturbances = o.disturbances;
  s.seed = o.seed;
  return s;
}
sim::ImuAxisConfig imu_config(sim::ImuAxisConfig c, const SitlOptions& o) {
  const double k = o.sensor_noise ? o.noise_scale : 0.0;
  c.noise_std *= k, c.bias_std *= k, c.bias_walk_std *= k;
  return c;
}
sim::EstimateConfig estimate_config(sim::EstimateConfig c, const SitlOptions& o) {
  if (o.estimate_latency_ms >= 0) c.latency_ms = o.estimate_latency_ms;
  const double k = o.sensor_noise ? o.noise_scale : 0.0;
  if (!o.sensor_noise) c.latency_ms = 0;
  c.position_noise_std *= k, c.velocity_noise_std *= k, c.attitude_noise_std *= k;
  return c;
}
// The vehicle as flown: the robot config with the options' wind in place of its disturbance.
sim::RobotConfig flown_robot(sim::RobotConfig r, const SitlOptions& o) {
  if (o.wind_force_std >= 0) {
    r.disturbance.force_std = o.wind_force_std;
    r.disturbance.correlation_time = o.wind_correlation_s;
  }
  return r;
}
}  // namespace

Sitl::Sitl(const sim::RobotConfig& robot, const SitlOptions& options)
    : robot_(robot),
      options_(options),
      board_(airframe_from_robot(robot)),
      vehicle_(flown_robot(robot, options), sim_options(robot, options)),
      imu_(imu_config(robot.gyro, options), imu_config(robot.accel, options), options.seed, 1),
      estimate_(estimate_config(robot.estimate, options), options.seed, 2),
      applied_(robot.motors.size(), 0.f),
      battery_(options.battery),
      thrusts_(robot.motors.size(), 0.0) {
  // Module order = run order within a step: estimator, commander, controller, mission.
  switch (board_.init(options.estimator_only)) {
    case boards::SitlBoard::InitError::kNone:
      break;
    case boards::SitlBoard::InitError::kEstimator:
      throw std::runtime_error("estimator: init failed");
    case boards::SitlBoard::InitError::kCommander:
      throw std::runtime_error("commander: init failed");
    case boards::SitlBoard::InitError::kMcControl:
      throw std::runtime_error(robot.source + ": mc_control cannot allocate this motor geometry");
    case boards::SitlBoard::InitError::kSetpointSquare:
      throw std::runtime_error("setpoint_square: init failed");
  }
  // The vehicle's own parameters (thrust curve, gyro rate) from the robot file; parameter files tune.
  apply_vehicle_params(robot, board_.params);
  motors_sub_.subscribe(board_.topics.actuator_motors);
  vehicle_.set_scales(options.vehicle_scales);
  sim::Vehicle::State s = vehicle_.state();
  vehicle_.reset(s);
}

Sitl::~Sitl() = default;

void Sitl::step() {
  msg::actuator_motors_s m;
  const bool board_published = motors_sub_.update(m);
  std::vector<float> remote(applied_.size(), 0.f);
  const bool apply = remote_ ? remote_->take_motors(&remote) : board_published;
  if (apply) {
    for (size_t j = 0; j < applied_.size(); ++j) {
      float c = remote_ ? remote[j] : m.control[j];
      applied_[j] = std::isfinite(c) ? std::clamp(c, 0.f, 1.f) : 0.f;
      vehicle_.set_command(static_cast<int>(j), applied_[j]);
    }
  }
  if (options_.thrust_sag > 0) {
    sim::ParamScales sc = options_.vehicle_scales;
    sc.thrust_coefficient *= 1.0 - options_.thrust_sag * std::min(1.0, vehicle_.time() / options_.thrust_sag_s);
    vehicle_.set_scales(sc);
  }
  vehicle_.step();
  ++steps_;
  const double t = vehicle_.time();
  board_.clock.set_us(static_cast<uint64_t>(std::llround(t * 1e6)));
  StepInputs in;
  in.now_us = board_.clock.now_us();
  const auto s = vehicle_.state();
  const Eigen::Vector3d omega = s.angular_velocity.cast<double>();
  const Eigen::Vector3d f_body = vehicle_.specific_force_body().cast<double>();
  if (imu_.update(t, omega, f_body)) {
    const auto& smp = imu_.sample();
    const uint64_t ts = static_cast<uint64_t>(std::llround(smp.time * 1e6));
    in.imu = true;
    msg::sensor_accel_s& a = in.accel;
    a.timestamp = in.now_us;
    a.timestamp_sample = ts;
    a.x = float(smp.accel.x()), a.y = float(smp.accel.y()), a.z = float(smp.accel.z());
    msg::sensor_gyro_s& g = in.gyro;
    g.timestamp = in.now_us;
    g.timestamp_sample = ts;
    g.x = float(smp.gyro.x()), g.y = float(smp.gyro.y()), g.z = float(smp.gyro.z());
  }
  const Eigen::Quaterniond q = s.attitude.cast<double>();
  if (estimate_.update(t, s.position.cast<double>(), s.velocity.cast<double>(), q)) {
    const auto& e = estimate_.latest();
    in.odometry = true;
    msg::vehicle_odometry_s& o = in.odometry_msg;
    o.timestamp = in.now_us;
    o.timestamp_sample = static_cast<uint64_t>(std::llround(e.time * 1e6));
    for (int i = 0; i < 3; ++i) {
      o.position[i] = float(e.position[i]);
      o.velocity[i] = float(e.velocity[i]);
    }
    o.q[0] = float(e.attitude.w()), o.q[1] = float(e.attitude.x()), o.q[2] = float(e.attitude.y()),
    o.q[3] = float(e.attitude.z());
  }
  if (in.odometry && options_.estimate_outage_at_s >= 0 && t >= options_.estimate_outage_at_s &&
      t < options_.estimate_outage_at_s + options_.estimate_outage_s)
    in.odometry = false;
  if (remote_) remote_->filter(in);
  if (in.imu) {
    board_.topics.sensor_accel.publish(in.accel);
    board_.topics.sensor_gyro.publish(in.gyro);
  }
  if (in.odometry) board_.topics.vehicle_odometry.publish(in.odometry_msg);
  publish_battery(t);
  board_.queue.run_pending();
  if (remote_) remote_->step(in);
  for (auto& f : observers_) f(*this);
}

// The battery drawn by the applied commands' thrust over the step; battery_status every 1/kBatteryRateHz.
void Sitl::publish_battery(double t) {
  if (battery_.config().cells <= 0) return;  // no battery: the board reports none
  for (size_t j = 0; j < thrusts_.size(); ++j) thrusts_[j] = sim::command_to_thrust(robot_.motors[j], applied_[j]);
  battery_.step(t - battery_time_, thrusts_);
  battery_time_ = t;
  const uint64_t slot = static_cast<uint64_t>(std::floor(t * kBatteryRateHz));
  if (battery_published_ != 0 && slot < battery_published_) return;
  battery_published_ = slot + 1;
  msg::battery_status_s b{};
  b.timestamp = board_.clock.now_us();
  b.voltage_v = float(battery_.voltage());
  b.current_a = float(battery_.current());
  b.discharged_mah = float(battery_.discharged_mah());
  b.remaining = float(battery_.charge());
  b.cell_count = static_cast<uint8_t>(std::clamp(battery_.config().cells, 0, int(msg::battery_status_s::kMaxCells)));
  for (int i = 0; i < b.cell_count; ++i) b.voltage_cell_v[i] = float(battery_.cell_voltage());
  b.connected = true;
  // PX4's default thresholds: BAT_LOW_THR 0.15, BAT_CRIT_THR 0.07, BAT_EMERGEN_THR 0.05.
  b.warning = b.remaining < 0.05f   ? msg::battery_status_s::kWarningEmergency
              : b.remaining < 0.07f ? msg::battery_status_s::kWarningCritical
              : b.remaining < 0.15f ? msg::battery_status_s::kWarningLow
                                    : msg::battery_status_s::kWarningNone;
  board_.topics.battery_status.publish(b);
}

void Sitl::run_for(double seconds) {
  const double end = time() + seconds - 1e-9;
  while (time() < end) step();
}

bool Sitl::run_until(const std::function<bool()>& pred, double timeout) {
  const double end = time() + timeout;
  while (time() < end) {
    if (pred()) return true;
    step();
  }
  return pred();
}

msg::vehicle_command_ack_s Sitl::command(uint32_t command, float p1, float p2, float p7) {
  msg::vehicle_command_s c{};
  c.timestamp = now_us();
  c.command = command;
  c.param1 = p1;
  c.param2 = p2;
  c.param3 = c.param4 = c.param5 = c.param6 = NAN;
  c.param7 = p7;
  c.source = 0;
  const uint32_t before = board_.topics.vehicle_command_ack.generation();
  board_.topics.vehicle_command.publish(c);
  board_.queue.run_pending();
  msg::vehicle_command_ack_s a = board_.topics.vehicle_command_ack.latest();
  if (board_.topics.vehicle_command_ack.generation() == before || a.command != command) {
    a = msg::vehicle_command_ack_s{};
    a.command = command;
    a.result = msg::vehicle_command_ack_s::kUnsupported;
    std::snprintf(a.reason, sizeof a.reason, "no answer");
  }
  if (remote_) {
    const int r = remote_->command(command, p1, p2, p7, now_us());
    if (r != a.result)
      throw std::runtime_error("hardware in the loop: command " + std::to_string(command) + " answered " +
                               std::to_string(r) + " by the remote firmware, " + std::to_string(a.result) +
                               " by the SITL board");
  }
  return a;
}

msg::vehicle_command_ack_s Sitl::set_mode(const std::string& name) {
  int id = board_.commander.mode_id(name.c_str());
  if (id < 0) {
    msg::vehicle_command_ack_s a{};
    a.command = msg::vehicle_command_s::kDoSetMode;
    a.result = msg::vehicle_command_ack_s::kDenied;
    std::snprintf(a.reason, sizeof a.reason, "unknown flight mode '%s'", name.c_str());
    return a;
  }
  return command(msg::vehicle_command_s::kDoSetMode, static_cast<float>(id));
}

}  // namespace nnfc::sitl
