#include "flight_firmware.h"

#include <math.h>

#include "core/context.h"
#include "core/thrust_curve.h"
#include "modules/commander/commander.h"
#include "modules/estimator/estimator.h"
#include "modules/logger/logger.h"
#include "modules/mc_control/mc_control.h"
#include "modules/neural_control/default_policy.h"
#include "modules/neural_control/neural_control.h"
#include "modules/setpoint_square/setpoint_square.h"
#include "robot_airframe.h"  // generated from the robot config (cmake/airframe_header.cmake)
#ifdef NNFC_M7_POLICY_UPLOAD_BYTES
#include "modules/mavlink/link_policy.h"
#endif

#ifdef NNFC_M7_PREPARED_POLICY
// The default policy verified and planned at build time (nn/prepare): no verifier in the image.
extern const nnfc::nn::ModelBase nnfc_prepared_policy;
#endif

namespace nnfc::m7_flight {
namespace {
namespace core = nnfc::core;
namespace msg = nnfc::msg;

// The log: ULog in a RAM buffer (large; in the AXI SRAM on the STM32H743). The fast topics at 100 Hz,
// the rest at their own rates, so that the 5 s flight fits.
// NNFC_M7_FLIGHT_LOG_KB: an image for QEMU alone may take more (the HITL image: a whole square).
#ifndef NNFC_M7_FLIGHT_LOG_KB
#define NNFC_M7_FLIGHT_LOG_KB 256
#endif
constexpr size_t kLogBytes = NNFC_M7_FLIGHT_LOG_KB * 1024;
__attribute__((section(".bss.big.flight_log"))) uint8_t g_log[kLogBytes];
logger::BufferSink g_sink{g_log, kLogBytes};
constexpr logger::LoggedTopic kLogged[] = {
    {"vehicle_local_position", 0}, {"vehicle_attitude", 10000},        {"vehicle_angular_velocity", 10000},
    {"trajectory_setpoint", 0},    {"actuator_motors", 10000},         {"vehicle_status", 0},
    {"neural_control", 10000},     {"vehicle_control_mode", 0},        {"vehicle_command_ack", 0},
    {"hover_thrust_estimate", 0},  {"external_force_estimate", 20000},
};

// Module storage (static: no heap, and too large for a stack frame); the logger last, so that it runs
// after the other modules in a step.
struct Firmware {
  msg::Topics topics;
  core::Params params;
  core::ManualClock clock;
  core::WorkQueue queue;
  core::Airframe airframe = robot_airframe();
  core::Context ctx{topics, params, clock, queue, airframe};
  estimator::Estimator estimator{ctx};
  commander::Commander commander{ctx};
  mc_control::McControl mc_control{ctx};
  setpoint_square::SetpointSquare square{ctx};
  neural_control::NeuralControl neural{ctx};
  logger::Logger logger{ctx, g_sink, "cortex_m7"};
  core::Subscription<msg::actuator_motors_s> motors{topics.actuator_motors};
  core::Subscription<msg::vehicle_status_s> status{topics.vehicle_status};
  int neural_id = -1;
};

Firmware g_firmware;
Firmware* g_fw = nullptr;  // set once init() ran

#ifdef NNFC_M7_POLICY_UPLOAD_BYTES
// Uploads need the module's own model tables (NNFC_NEURAL_MAX_TENSORS > 0: the image compiles the module
// with them) and RAM for two slots (in the big region, beside the log).
static_assert(neural_control::NeuralControl::kMaxTensors > 0, "policy uploads need the neural module's tables");
using PolicyUpload = mavlink::NeuralPolicyUpload<NNFC_M7_POLICY_UPLOAD_BYTES>;
__attribute__((section(".bss.big.policy_upload"))) PolicyUpload g_upload{g_firmware.neural, &g_firmware.logger};
#endif
msg::vehicle_status_s g_status{};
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
  f.neural_id = f.commander.register_external_mode("neural");
  if (f.neural_id < 0) return *why = "commander refused the neural mode", false;
  f.neural.set_mode_id(f.neural_id);
  if (!f.logger.init(kLogged)) return *why = f.logger.error(), false;
#ifdef NNFC_M7_POLICY_UPLOAD_BYTES
  // Which policy flies until an upload switches (each switch is logged by the upload target).
  const nn::detail::ModelState& built_in = f.neural.model().state();
  PolicyUpload::log_policy(f.logger, f.neural, built_in.base, built_in.size, "compiled-in");
#endif
  return true;
}

mavlink::PolicyTarget* policy_target() {
#ifdef NNFC_M7_POLICY_UPLOAD_BYTES
  return &g_upload;
#else
  return nullptr;
#endif
}

bool set_param(const char* name, float value) { return g_fw->params.set(name, value) == core::ParamResult::Ok; }

void set_time(uint64_t now_us) { g_fw->clock.set_us(now_us); }

void publish_imu(uint32_t age_us, const float accel[3], const float gyro[3]) {
  Firmware& f = *g_fw;
  const uint64_t now = f.clock.now_us();
  msg::sensor_accel_s a{};
  a.timestamp = now;
  a.timestamp_sample = now - age_us;
  a.x = accel[0], a.y = accel[1], a.z = accel[2];
  f.topics.sensor_accel.publish(a);
  msg::sensor_gyro_s g{};
  g.timestamp = now;
  g.timestamp_sample = now - age_us;
  g.x = gyro[0], g.y = gyro[1], g.z = gyro[2];
  f.topics.sensor_gyro.publish(g);
}

void publish_odometry(uint32_t age_us, const float position[3], const float velocity[3], const float q[4]) {
  Firmware& f = *g_fw;
  const uint64_t now = f.clock.now_us();
  msg::vehicle_odometry_s o{};
  o.timestamp = now;
  o.timestamp_sample = now - age_us;
  for (int k = 0; k < 3; ++k) o.position[k] = position[k], o.velocity[k] = velocity[k];
  for (int k = 0; k < 4; ++k) o.q[k] = q[k];
  f.topics.vehicle_odometry.publish(o);
}

void run_pending() { g_fw->queue.run_pending(); }

int command(uint32_t cmd, float p1, float p2, float p7) {
  msg::vehicle_command_s c{};
  c.timestamp = g_fw->clock.now_us();
  c.command = cmd;
  c.param1 = p1;
  c.param2 = p2;
  c.param3 = c.param4 = c.param5 = c.param6 = NAN;
  c.param7 = p7;
  auto& acks = g_fw->topics.vehicle_command_ack;
  const uint32_t before = acks.generation();
  g_fw->topics.vehicle_command.publish(c);
  g_fw->queue.run_pending();
  if (acks.generation() == before || acks.latest().command != cmd) return -1;
  return acks.latest().result;
}

const char* module_name(int module) {
  static const char* const kNames[kModuleCount] = {"estimator",       "commander", "mc_control",
                                                   "setpoint_square", "neural",    "logger"};
  return module >= 0 && module < kModuleCount ? kNames[module] : "other";
}

void set_run_observer(core::RunObserver* observer) { g_fw->queue.set_observer(observer); }

int module_of(const core::WorkItem& item) {
  const Firmware& f = *g_fw;
  const core::WorkItem* const items[kModuleCount] = {&f.estimator, &f.commander, &f.mc_control,
                                                     &f.square,    &f.neural,    &f.logger};
  for (int k = 0; k < kModuleCount; ++k)
    if (items[k] == &item) return k;
  return -1;
}

void read_outputs(Outputs* r) {
  Firmware& f = *g_fw;
  *r = Outputs{};
  msg::actuator_motors_s m;
  if (f.motors.update(m)) {
    r->motors_published = true;
    for (int k = 0; k < 4; ++k) r->motors[k] = m.control[k];
  }
  f.status.update(g_status);
  r->nav_state = g_status.nav_state;
  r->armed = g_status.arming_state == msg::vehicle_status_s::kArmingStateArmed;
}

int neural_mode_id() { return g_fw ? g_fw->neural_id : -1; }
uint32_t neural_steps() { return g_fw ? g_fw->neural.steps() : 0; }
size_t log_bytes() { return g_sink.size(); }
uint32_t log_dropped() { return g_fw ? g_fw->logger.dropped() : 0; }
const uint8_t* log_data() { return g_sink.data(); }
float thrust_fraction(float c) {
  const int fac = g_fw ? g_fw->params.find("THR_MDL_FAC") : -1;
  return core::command_to_thrust_fraction(c, fac >= 0 ? g_fw->params.get(fac) : 1.f);
}

}  // namespace nnfc::m7_flight
