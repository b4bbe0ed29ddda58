#include "flight_firmware.h"

#include <math.h>

#include "core/context.h"
#include "modules/commander/commander.h"
#include "modules/estimator/estimator.h"
#include "modules/logger/logger.h"
#include "modules/mc_control/mc_control.h"
#include "modules/neural_control/default_policy.h"
#include "modules/neural_control/neural_control.h"
#include "modules/neural_control/neural_mode.h"
#include "modules/setpoint_square/setpoint_square.h"

#ifdef NNFC_M7_PREPARED_POLICY
// The default policy verified and planned at build time (nn/prepare): no verifier in the image.
extern const nnfc::nn::ModelBase nnfc_prepared_policy;
#endif

namespace nnfc::m7_flight {
namespace {
namespace core = nnfc::core;
namespace msg = nnfc::msg;

constexpr uint64_t kImuPeriodUs = 1538;   // 650 Hz (rounded like a real timer)
constexpr uint32_t kPoseEvery = 6;        // external pose every 6th IMU sample (~108 Hz)
constexpr float kPi = 3.14159265358979f;

// X500 as configs/robots/x500.yaml gives it (PX4 quad-X order, body FRD).
core::Airframe x500() {
  core::Airframe a;
  a.num_motors = 4;
  const float p = 0.174f;
  const float pos[4][2] = {{p, p}, {-p, -p}, {p, -p}, {-p, p}};
  const float dir[4] = {1, 1, -1, -1};
  for (int i = 0; i < 4; ++i) {
    auto& m = a.motors[i];
    m.position[0] = pos[i][0], m.position[1] = pos[i][1], m.position[2] = 0;
    m.axis[0] = 0, m.axis[1] = 0, m.axis[2] = -1;
    m.km = dir[i] * 0.025f;
    m.max_thrust = 20.f;
  }
  a.mass = 1.656f;
  a.inertia[0] = 0.0139f, a.inertia[1] = 0.0139f, a.inertia[2] = 0.0246f;
  return a;
}

// The log: ULog in a RAM buffer (large; in the AXI SRAM on the STM32H743). The fast topics at 100 Hz,
// the rest at their own rates, so that the 5 s flight fits.
constexpr size_t kLogBytes = 256 * 1024;
__attribute__((section(".bss.big.flight_log"))) uint8_t g_log[kLogBytes];
logger::BufferSink g_sink{g_log, kLogBytes};
constexpr logger::LoggedTopic kLogged[] = {
    {"vehicle_local_position", 0},      {"vehicle_attitude", 10000}, {"vehicle_angular_velocity", 10000},
    {"trajectory_setpoint", 0},         {"actuator_motors", 10000},  {"vehicle_status", 0},
    {"neural_control", 10000},          {"vehicle_control_mode", 0}, {"vehicle_command_ack", 0},
};

// Module storage (static: no heap, and too large for a stack frame); the logger last, so that it runs
// after the other modules in a step.
struct Firmware {
  msg::Topics topics;
  core::Params params;
  core::ManualClock clock;
  core::WorkQueue queue;
  core::Airframe airframe = x500();
  core::Context ctx{topics, params, clock, queue, airframe};
  estimator::Estimator estimator{ctx};
  commander::Commander commander{ctx};
  mc_control::McControl mc_control{ctx};
  setpoint_square::SetpointSquare square{ctx};
  neural_control::NeuralControl neural{ctx};
  neural_control::NeuralMode neural_mode{neural};
  logger::Logger logger{ctx, g_sink, "cortex_m7"};
  core::Subscription<msg::actuator_motors_s> motors{topics.actuator_motors};
  core::Subscription<msg::vehicle_status_s> status{topics.vehicle_status};
  int neural_id = -1;
};

Firmware g_firmware;
Firmware* g_fw = nullptr;  // set once init() ran
msg::vehicle_status_s g_status{};

// The vehicle's motion in the scenario (NED, FRD): on the ground until 0.7 s, a smooth climb to 1 m
// over 2 s, a slow drift in x afterwards; attitude a small roll/pitch/yaw oscillation.
struct Truth {
  float pos[3], vel[3], acc[3];
  float euler[3], rates[3];
};

Truth truth(double t) {
  Truth s{};
  const double t0 = 0.7, T = 2.0;
  double z = 0, vz = 0, az = 0;
  if (t > t0 + T) {
    z = -1.0;
  } else if (t > t0) {
    const double u = (t - t0) / T;
    z = -0.5 * (1 - cos(kPi * u));
    vz = -0.5 * kPi / T * sin(kPi * u);
    az = -0.5 * (kPi / T) * (kPi / T) * cos(kPi * u);
  }
  const double x = t > 3.0 ? 0.05 * (t - 3.0) : 0.0, vx = t > 3.0 ? 0.05 : 0.0;
  s.pos[0] = float(x), s.pos[1] = 0.f, s.pos[2] = float(z);
  s.vel[0] = float(vx), s.vel[1] = 0.f, s.vel[2] = float(vz);
  s.acc[2] = float(az);
  const double air = t > t0 ? 1.0 : 0.0;  // no wobble on the ground
  const double w[3] = {2 * kPi * 1.3, 2 * kPi * 0.9, 2 * kPi * 0.4};
  const double amp[3] = {0.02 * air, 0.015 * air, 0.01 * air};
  for (int i = 0; i < 3; ++i) {
    s.euler[i] = float(amp[i] * sin(w[i] * t));
    s.rates[i] = float(amp[i] * w[i] * cos(w[i] * t));  // small angles: body rates ~ Euler rates
  }
  return s;
}

void quat_from_euler(const float e[3], float q[4]) {
  const float cr = cosf(e[0] / 2), sr = sinf(e[0] / 2), cp = cosf(e[1] / 2), sp = sinf(e[1] / 2);
  const float cy = cosf(e[2] / 2), sy = sinf(e[2] / 2);
  q[0] = cr * cp * cy + sr * sp * sy;
  q[1] = sr * cp * cy - cr * sp * sy;
  q[2] = cr * sp * cy + sr * cp * sy;
  q[3] = cr * cp * sy - sr * sp * cy;
}

void command(uint32_t cmd, float p1, float p2 = NAN, float p7 = NAN) {
  msg::vehicle_command_s c{};
  c.timestamp = g_fw->clock.now_us();
  c.command = cmd;
  c.param1 = p1;
  c.param2 = p2;
  c.param3 = c.param4 = c.param5 = c.param6 = NAN;
  c.param7 = p7;
  g_fw->topics.vehicle_command.publish(c);
  g_fw->queue.run_pending();
}
}  // namespace

bool init(const char** why) {
  *why = nullptr;
  if (g_fw) return true;
  g_fw = &g_firmware;
  Firmware& f = *g_fw;
  if (!f.estimator.init()) return *why = "estimator: init failed", false;
  if (!f.commander.init()) return *why = "commander: init failed", false;
  if (!f.mc_control.init()) return *why = "mc_control: init failed (allocation)", false;
  if (!f.square.init()) return *why = "setpoint_square: init failed", false;
  if (!f.neural.init()) return *why = "neural_control: init failed", false;
  static nn::Error err;
#ifdef NNFC_M7_PREPARED_POLICY
  if (!f.neural.use_model(nnfc_prepared_policy, &err)) return *why = err.message, false;
#else
  const neural_control::PolicyBlob policy = neural_control::default_policy();
  if (policy.size == 0) return *why = "no compiled-in policy", false;
  if (!f.neural.load_model(policy.data, policy.size, &err)) return *why = err.message, false;
#endif
  f.neural_id = f.commander.register_mode(f.neural_mode);
  if (f.neural_id < 0) return *why = "commander refused the neural mode", false;
  f.neural.set_mode_id(f.neural_id);

  if (!f.logger.init(kLogged)) return *why = f.logger.error(), false;
  return true;
}

StepResult step(uint32_t i) {
  Firmware& f = *g_fw;
  const uint64_t now = 1000000u + uint64_t(i) * kImuPeriodUs;
  const double t = double(i) * kImuPeriodUs * 1e-6;
  f.clock.set_us(now);
  const Truth s = truth(t);
  // IMU: specific force in body FRD (small angles: gravity along body z, minus the climb acceleration).
  msg::sensor_accel_s a{};
  a.timestamp = a.timestamp_sample = now;
  a.x = -9.81f * s.euler[1], a.y = 9.81f * s.euler[0], a.z = -9.81f + s.acc[2];
  f.topics.sensor_accel.publish(a);
  msg::sensor_gyro_s g{};
  g.timestamp = g.timestamp_sample = now;
  g.x = s.rates[0], g.y = s.rates[1], g.z = s.rates[2];
  f.topics.sensor_gyro.publish(g);
  if (i % kPoseEvery == 0) {
    msg::vehicle_odometry_s o{};
    o.timestamp = now;
    o.timestamp_sample = now - 10000 < now ? now - 10000 : 0;  // 10 ms latency, as the X500 config
    const Truth late = truth(t - 0.01);
    for (int k = 0; k < 3; ++k) o.position[k] = late.pos[k], o.velocity[k] = late.vel[k];
    quat_from_euler(late.euler, o.q);
    f.topics.vehicle_odometry.publish(o);
  }
  f.queue.run_pending();

  // The flight: arm at 0.5 s, take off to 1 m at 0.6 s, neural mode at 3.4 s, position mode at 4.5 s.
  using C = msg::vehicle_command_s;
  if (i == 325) command(C::kComponentArmDisarm, 1.f);
  if (i == 390) command(C::kNavTakeoff, NAN, NAN, 1.f);
  if (i == 2210) command(C::kDoSetMode, float(f.neural_id));
  if (i == 2925) command(C::kDoSetMode, float(commander::Commander::kPositionMode));

  StepResult r;
  msg::actuator_motors_s m;
  if (f.motors.update(m)) {
    r.motors_published = true;
    for (int k = 0; k < 4; ++k) r.motors[k] = m.control[k];
  }
  f.status.update(g_status);
  r.nav_state = g_status.nav_state;
  r.armed = g_status.arming_state == msg::vehicle_status_s::kArmingStateArmed;
  return r;
}

int neural_mode_id() { return g_fw ? g_fw->neural_id : -1; }
uint32_t neural_steps() { return g_fw ? g_fw->neural.steps() : 0; }
size_t log_bytes() { return g_sink.size(); }
uint32_t log_dropped() { return g_fw ? g_fw->logger.dropped() : 0; }
const uint8_t* log_data() { return g_sink.data(); }

}  // namespace nnfc::m7_flight
