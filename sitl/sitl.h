// SITL: the firmware on the SITL board (firmware/boards/sitl: estimator, commander, mc_control,
// setpoint_square, plus any module a caller adds through context()) against the simulator in lockstep. Each step: the
// simulator advances one dt with the motor commands last published on actuator_motors; the clock jumps to the
// simulator's time; the IMU and estimate models publish sensor_gyro/sensor_accel/vehicle_odometry when they have a new
// sample (at their own rates); the work queue runs the modules those publishes triggered.
//
// The firmware gets the robot as plain data (core::Airframe, built from the nominal RobotConfig); the
// flown vehicle may differ (SitlOptions::vehicle_scales: e.g. slower motors), as a real one would.
#pragma once
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "boards/sitl/sitl_board.h"
#include "sim/battery.h"
#include "sim/robot_config.h"
#include "sim/sensors.h"
#include "sim/vehicle.h"

namespace nnfc::sitl {

struct SitlOptions {
  double sim_dt = 0;                // s; 0: half the gyro period (two physics steps per gyro sample)
  uint64_t seed = 1;                // sensor noise and disturbances
  bool sensor_noise = true;         // false: IMU and estimate without noise, bias and latency
  bool disturbances = true;         // the robot config's random wrench
  sim::ParamScales vehicle_scales;  // the flown vehicle relative to the robot config (firmware unaware)
  sim::Integrator integrator = sim::Integrator::kRk4;
  // Harsher conditions than the robot config's (the robustness suite's rows):
  double noise_scale = 1;           // IMU and estimate noise and biases x this
  double estimate_latency_ms = -1;  // < 0: the robot config's
  double wind_force_std = -1;       // N per world axis, Gauss-Markov gusts; < 0: the robot config's disturbance
  double wind_correlation_s = 1;    // s, with wind_force_std
  double thrust_sag = 0;            // thrust falls linearly by this fraction over thrust_sag_s (battery sag)
  double thrust_sag_s = 40;
  // The external estimate (motion capture) drops out: no vehicle_odometry from estimate_outage_at_s for
  // estimate_outage_s seconds of simulated time (at < 0: never).
  double estimate_outage_at_s = -1;
  double estimate_outage_s = 0;
  // Only the estimator runs (no commander, cascade or mission): the caller drives the motors through
  // vehicle().set_command(), as `nnfc eval` flies a policy on the board's sensors and estimator.
  bool estimator_only = false;
  // The flight battery the board reports (battery_status at kBatteryRateHz; sim/battery.h): telemetry
  // only, the dynamics do not depend on it. cells 0: no battery (nothing published; the link then reports
  // it unknown, as a board without a battery sensor).
  sim::BatteryConfig battery;
};

// What the sensor models published into the firmware in one step (sensor_accel/sensor_gyro when imu,
// vehicle_odometry when odometry).
struct StepInputs {
  uint64_t now_us = 0;
  bool imu = false;
  msg::sensor_accel_s accel{};
  msg::sensor_gyro_s gyro{};
  bool odometry = false;
  msg::vehicle_odometry_s odometry_msg{};
};

// Another copy of the firmware that flies the vehicle (hardware in the loop: sitl/hitl.h). The SITL
// board keeps running beside it on the same inputs, as the host's twin the flight logic reads and the
// remote's commands are compared with; the simulator's motors follow the remote.
class RemoteFirmware {
 public:
  virtual ~RemoteFirmware() = default;
  // Before the step's inputs are published: withholds what a link fault loses (for both copies).
  virtual void filter(StepInputs& in) = 0;
  // After the SITL board ran the step: the remote runs it on the same inputs.
  virtual void step(const StepInputs& in) = 0;
  // The remote's motor commands for the next step; false when it published none since the last call.
  virtual bool take_motors(std::vector<float>* commands) = 0;
  // A vehicle_command at the board's time: the remote's vehicle_command_ack result (-1: no answer).
  virtual int command(uint32_t command, float p1, float p2, float p7, uint64_t now_us) = 0;
  // Where the remote writes the flight's ULog at the end ("" none): the log comes from it, not the board.
  virtual void set_log_file(const std::string& path) = 0;
};

// Plain-data robot description for the firmware.
core::Airframe airframe_from_robot(const sim::RobotConfig& robot);

class Sitl {
 public:
  // Throws std::runtime_error if the firmware refuses the robot (e.g. allocation impossible).
  explicit Sitl(const sim::RobotConfig& robot, const SitlOptions& options = {});
  ~Sitl();

  core::Context& context() { return board_.ctx; }
  msg::Topics& topics() { return board_.topics; }
  core::Params& params() { return board_.params; }
  commander::Commander& commander() { return board_.commander; }
  const mc_control::McControl& mc_control() const { return board_.mc_control; }
  const core::Airframe& airframe() const { return board_.airframe; }
  const sim::RobotConfig& robot() const { return robot_; }
  sim::Vehicle& vehicle() { return vehicle_; }
  const sim::Vehicle& vehicle() const { return vehicle_; }

  void step();
  void run_for(double seconds);
  // Steps until pred() holds (true) or `timeout` seconds pass (false).
  bool run_until(const std::function<bool()>& pred, double timeout);
  double time() const { return vehicle_.time(); }
  uint64_t now_us() const { return board_.clock.now_us(); }
  uint64_t steps() const { return steps_; }

  // Publishes a vehicle_command, runs the queue, returns its acknowledgement (result kDenied with a
  // reason on refusal; kUnsupported "no answer" if nobody acknowledged it).
  msg::vehicle_command_ack_s command(uint32_t command, float p1 = 0, float p2 = 0, float p7 = NAN);
  msg::vehicle_command_ack_s set_mode(const std::string& name);

  // The external estimate drops out from `at_s` (simulated time) for `duration_s` (SitlOptions).
  void set_estimate_outage(double at_s, double duration_s) {
    options_.estimate_outage_at_s = at_s;
    options_.estimate_outage_s = duration_s;
  }
  // Called after every step (recorders, loggers on the host side).
  void add_step_observer(std::function<void(const Sitl&)> f) { observers_.push_back(std::move(f)); }
  // Hardware in the loop: `remote` flies, the board runs beside it (nullptr: the board flies).
  void set_remote(RemoteFirmware* remote) { remote_ = remote; }
  RemoteFirmware* remote() const { return remote_; }
  // Last motor commands applied to the simulator (NaN -> 0).
  const std::vector<float>& applied_commands() const { return applied_; }
  const sim::BatteryModel& battery() const { return battery_; }
  static constexpr double kBatteryRateHz = 10;  // battery_status publications (PX4's battery is 10 Hz+)

 private:
  sim::RobotConfig robot_;
  SitlOptions options_;
  boards::SitlBoard board_;
  sim::Vehicle vehicle_;
  sim::ImuModel imu_;
  sim::EstimateModel estimate_;
  core::Subscription<msg::actuator_motors_s> motors_sub_;
  void publish_battery(double t);
  std::vector<float> applied_;
  sim::BatteryModel battery_;
  std::vector<double> thrusts_;  // the applied commands' steady thrust, N (the battery's load)
  double battery_time_ = 0;      // s, the battery model's time
  uint64_t battery_published_ = 0;
  std::vector<std::function<void(const Sitl&)>> observers_;
  uint64_t steps_ = 0;
  RemoteFirmware* remote_ = nullptr;
};

}  // namespace nnfc::sitl
