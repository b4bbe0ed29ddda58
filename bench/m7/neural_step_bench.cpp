// Instructions of one whole neural control step on the emulated M7 (bench/m7/insn_count.h): the
// vehicle_angular_velocity publish that triggers neural_control and the work queue running it
// (inputs, checks, observation, inference, action mapping, actuator_motors + neural_control publish),
// with the default policy compiled into the firmware (prepared at build time). Regions: 0 = empty pair, 1..3 = steps.
// The estimates it reads are published before each region (they are other modules' work).
#include <stdint.h>

#include "bench.h"
#include "console.h"
#include "core/context.h"
#include "modules/neural_control/neural_control.h"

// The default policy, verified and planned at build time (nn/prepare), as the flight image runs it.
extern const nnfc::nn::ModelBase nnfc_prepared_policy;

namespace nc = nnfc::neural_control;
namespace core = nnfc::core;
namespace msg = nnfc::msg;
namespace con = nnfc::m7::console;

namespace {
constexpr int kModeId = 5;

// Board state at file scope (the module and topics are large for a stack frame), in named sections so
// that the size report finds the module's and the topics' RAM in the map file.
__attribute__((section(".bss.nnfc_topics"))) msg::Topics g_topics;
core::Params g_params;
core::ManualClock g_clock;
core::WorkQueue g_queue;
core::Airframe g_airframe;
core::Context g_ctx{g_topics, g_params, g_clock, g_queue, g_airframe};
__attribute__((section(".bss.nnfc_neural_module"))) nc::NeuralControl g_neural{g_ctx};

void report(const char* key, uint64_t value) {
  con::write("bench: ");
  con::write(key);
  con::write("=");
  con::write_uint(value);
  con::write("\n");
}
}  // namespace

int main() {
  g_airframe.num_motors = 4;
  for (int i = 0; i < 4; ++i) g_airframe.motors[i].max_thrust = 20.f;
  g_airframe.mass = 1.656f;
  const float arms[4][2] = {{0.174f, 0.174f}, {-0.174f, -0.174f}, {0.174f, -0.174f}, {-0.174f, 0.174f}};
  for (int i = 0; i < 4; ++i)
    g_airframe.motors[i].position[0] = arms[i][0], g_airframe.motors[i].position[1] = arms[i][1];
  g_airframe.inertia[0] = g_airframe.inertia[1] = 0.0139f;
  g_airframe.inertia[2] = 0.0246f;
  nnfc::nn::Error err;
  if (!g_neural.init() || !g_neural.use_model(nnfc_prepared_policy, &err)) {
    con::write("neural_step_bench: cannot load the default policy: ");
    con::write(err.message);
    con::write("\n");
    return 1;
  }
  g_neural.set_mode_id(kModeId);
  g_clock.set_us(1000000);
  msg::home_position_s home{};  // the takeoff point, 1 m below: the envelope's floor check runs too
  home.timestamp = g_clock.now_us();
  g_topics.home_position.publish(home);
  msg::vehicle_control_mode_s mode{};
  mode.timestamp = g_clock.now_us();
  mode.nav_state = kModeId;
  mode.flag_armed = true;
  g_topics.vehicle_control_mode.publish(mode);
  core::Subscription<msg::actuator_motors_s> motors{g_topics.actuator_motors};

  bench_begin();
  bench_end();
  int published = 0;
  for (int step = 0; step < 4; ++step) {  // step 0 enters the mode (takes the hold point): not measured
    g_clock.advance_us(1538);             // 650 Hz
    msg::vehicle_attitude_s a{};
    a.timestamp = a.timestamp_sample = g_clock.now_us();
    a.q[0] = 0.9998f, a.q[1] = 0.01f, a.q[2] = -0.015f, a.q[3] = 0.005f;
    g_topics.vehicle_attitude.publish(a);
    msg::vehicle_local_position_s l{};
    l.timestamp = l.timestamp_sample = g_clock.now_us();
    l.x = 0.05f * step, l.y = -0.02f, l.z = -1.0f;
    l.vx = 0.1f, l.vy = 0.0f, l.vz = -0.05f;
    l.xy_valid = l.z_valid = l.v_xy_valid = l.v_z_valid = true;
    g_topics.vehicle_local_position.publish(l);
    msg::vehicle_angular_velocity_s w{};
    w.timestamp = w.timestamp_sample = g_clock.now_us();
    w.xyz[0] = 0.02f, w.xyz[1] = -0.01f, w.xyz[2] = 0.003f;
    g_queue.run_pending();  // nothing else is queued: the region holds the neural step only
    if (step > 0) bench_begin();
    g_topics.vehicle_angular_velocity.publish(w);
    g_queue.run_pending();
    if (step > 0) bench_end();
    msg::actuator_motors_s m;
    if (motors.update(m)) ++published;
  }
  report("neural_steps_published", static_cast<uint64_t>(published));
  report("neural_module_object_bytes", sizeof(nc::NeuralControl));
  report("neural_arena_bytes", nc::NeuralControl::kArenaBytes);
  report("policy_arena_bytes_needed", g_neural.model().arena_bytes());
  if (published != 4 || g_neural.steps() != 4) {
    con::write("neural_step_bench: the module did not publish motor commands on every step\n");
    return 1;
  }
  return 0;
}
