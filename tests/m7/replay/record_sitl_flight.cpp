#include "record_sitl_flight.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "sensor_sequence.h"
#include "sim/robot_config.h"
#include "sitl/neural_controller.h"
#include "sitl/param_file.h"
#include "sitl/sitl.h"

namespace nnfc::m7_replay {
namespace {

// The flight, kept short so that the file stays near 100 KB (~23 KB per second of flight: 650 IMU and
// 100 pose records; sensor noise leaves nothing to compress): the square's setpoints change every
// kSetpointPeriod seconds (NN_TEST_TIME), and the neural mode flies kNeuralSeconds of it (the start
// point, the first corner and the way to the second).
constexpr float kSetpointPeriod = 0.7f;
constexpr double kNeuralSeconds = 2.1;

struct Writer {
  std::vector<uint8_t> out;
  void raw(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  }
  template <class T>
  void put(T v) {
    raw(&v, sizeof v);
  }
  void u16(uint64_t v, const char* what) {
    if (v > 0xffff)
      throw std::runtime_error(std::string("record_sitl_flight: ") + what + " " + std::to_string(v) +
                               " does not fit 16 bits");
    put(uint16_t(v));
  }
};

}  // namespace

Recording record_sitl_flight(const std::string& source_dir) {
  const sim::RobotConfig robot = sim::load_robot_config(source_dir + "/configs/robots/x500.yaml");
  sitl::SitlOptions so;
  so.seed = 1;
  sitl::Sitl sitl(robot, so);
  auto neural = neural_control::add_neural_controller(sitl, "");  // the compiled-in policy
  sitl::load_param_file(source_dir + "/configs/params/x500.yaml", sitl.params());
  sitl::set_param_or_throw(sitl.params(), "NN_TEST_TIME", kSetpointPeriod, "record_sitl_flight");

  auto& topics = sitl.topics();
  Recording rec;
  Writer body;
  uint32_t num_records = 0;
  uint64_t t0 = 0, last_time = 0;
  uint32_t gyro_gen = topics.sensor_gyro.generation(), odom_gen = topics.vehicle_odometry.generation();
  uint32_t motors_gen = topics.actuator_motors.generation();
  uint32_t neural_gen = topics.neural_control.generation();

  auto begin_record = [&](uint8_t flags) {
    const uint64_t now = sitl.now_us();
    if (num_records == 0) t0 = last_time = now;
    body.put(flags);
    body.u16(now - last_time, "time step (us)");
    last_time = now;
    ++num_records;
  };
  auto end_record = [&] {  // what the firmware published while the record was processed
    RecordedMotors m;
    if (topics.actuator_motors.generation() != motors_gen) {
      motors_gen = topics.actuator_motors.generation();
      m.published = true;
      for (int k = 0; k < 4; ++k) m.motors[k] = topics.actuator_motors.latest().control[k];
    }
    rec.motors.push_back(m);
  };
  sitl.add_step_observer([&](const sitl::Sitl& s) {
    const bool imu = topics.sensor_gyro.generation() != gyro_gen;
    const bool odom = topics.vehicle_odometry.generation() != odom_gen;
    if (topics.neural_control.generation() != neural_gen) {
      neural_gen = topics.neural_control.generation();
      ++rec.neural_steps;
    }
    if (!imu && !odom) return;  // nothing reached the firmware in this step
    gyro_gen = topics.sensor_gyro.generation();
    odom_gen = topics.vehicle_odometry.generation();
    begin_record(uint8_t((imu ? kImu : 0) | (odom ? kOdometry : 0)));
    const uint64_t now = s.now_us();
    if (imu) {
      const auto& a = topics.sensor_accel.latest();
      const auto& g = topics.sensor_gyro.latest();
      if (a.timestamp_sample != g.timestamp_sample || a.timestamp != now || g.timestamp != now)
        throw std::runtime_error("record_sitl_flight: accel and gyro samples are not published together");
      body.u16(now - g.timestamp_sample, "IMU sample age (us)");
      for (float v : {a.x, a.y, a.z, g.x, g.y, g.z}) body.put(v);
    }
    if (odom) {
      const auto& o = topics.vehicle_odometry.latest();
      body.u16(now - o.timestamp_sample, "odometry age (us)");
      for (float v : o.position) body.put(v);
      for (float v : o.velocity) body.put(v);
      for (float v : o.q) body.put(v);
    }
    end_record();
  });
  // A command as Sitl::command publishes it (params 3-6 NaN), recorded as a record of its own.
  auto command = [&](uint32_t cmd, float p1, float p2, float p7, const char* what) {
    begin_record(kCommand);
    body.u16(cmd, "command id");
    for (float v : {p1, p2, p7}) body.put(v);
    const auto ack = sitl.command(cmd, p1, p2, p7);
    end_record();
    if (ack.result != msg::vehicle_command_ack_s::kAccepted)
      throw std::runtime_error(std::string("record_sitl_flight: ") + what + " refused: " + ack.reason);
  };
  using C = msg::vehicle_command_s;
  sitl.run_for(0.3);  // the estimator sees a few estimates before arming
  command(C::kComponentArmDisarm, 1.f, 0.f, NAN, "arming");
  command(C::kNavTakeoff, 0.f, 0.f, 1.f, "takeoff to 1 m");
  if (!sitl.run_until([&] { return sitl.commander().current_mode() == commander::Commander::kPositionMode; }, 20.0))
    throw std::runtime_error("record_sitl_flight: takeoff did not finish within 20 s");
  sitl.run_for(0.2);
  command(C::kDoSetMode, float(neural->mode_id), 0.f, NAN, "neural mode");
  command(C::kMissionStart, 0.f, 0.f, NAN, "mission start");
  sitl.run_for(kNeuralSeconds);
  command(C::kDoSetMode, float(commander::Commander::kPositionMode), 0.f, NAN, "position mode");
  sitl.run_for(0.1);
  if (sitl.vehicle().crashed()) throw std::runtime_error("record_sitl_flight: the vehicle crashed");
  rec.flight_seconds = double(last_time - t0) * 1e-6;

  Writer w;
  w.raw(kMagic, sizeof kMagic);
  w.put(t0);
  std::vector<int> changed;  // the parameters the flight set (all others are the firmware's defaults)
  const core::Params& p = sitl.params();
  for (int i = 0; i < p.count(); ++i)
    if (!p.is_default(i)) changed.push_back(i);
  w.put(uint16_t(changed.size()));
  w.put(num_records);
  for (int i : changed) {
    char name[kParamNameBytes] = {};  // PX4 names have at most 16 characters: no terminator needed
    std::memcpy(name, p.def(i).name, std::min(std::strlen(p.def(i).name), sizeof name));
    w.raw(name, sizeof name);
    w.put(p.get(i));
  }
  w.raw(body.out.data(), body.out.size());
  rec.bytes = std::move(w.out);
  return rec;
}

}  // namespace nnfc::m7_replay
