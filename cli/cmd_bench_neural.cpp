// `nnfc bench neural [--json] [--policy FILE]`: host time of one whole neural control step (the gyro
// publish that triggers neural_control, its checks, observation, inference, action mapping and the two
// publishes) against the policy's inference alone, on a bare board (no simulator). Thread CPU time, so
// the figures hold on a busy machine. The Cortex-M7 figures are `nnfc bench m7`.
#include <time.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.h"
#include "json_out.h"
#include "boards/sitl/sitl_board.h"
#include "export/tflite_file.h"
#include "modules/neural_control/default_policy.h"
#include "modules/neural_control/neural_control.h"

namespace nnfc::cli {
namespace {

namespace nc = neural_control;

double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

struct Board : boards::BareBoard {
  nc::NeuralControl neural{ctx};
};

struct Options {
  std::string policy;
  long steps = 200000;
  bool json = false;
};

int run(const Options& o) {
  exporter::AlignedFile file;
  const uint8_t* data = nullptr;
  size_t size = 0;
  std::string source;
  if (o.policy.empty()) {
    const nc::PolicyBlob p = nc::default_policy();
    data = p.data, size = p.size, source = std::string("compiled-in ") + p.source;
  } else {
    file = exporter::read_tflite(o.policy);
    data = file.data(), size = file.size(), source = o.policy;
  }
  auto b = std::make_unique<Board>();
  b->airframe.num_motors = 4;
  for (int i = 0; i < 4; ++i) b->airframe.motors[i].max_thrust = 20.f;
  b->airframe.mass = 1.656f;
  nn::Error err;
  if (!b->neural.init() || !b->neural.load_model(data, size, &err))
    throw std::runtime_error(source + ": not a usable policy: " + err.message);
  b->neural.set_mode_id(5);
  b->clock.set_us(1000000);
  msg::vehicle_control_mode_s mode{};
  mode.timestamp = b->clock.now_us();
  mode.nav_state = 5;
  mode.flag_armed = true;
  b->topics.vehicle_control_mode.publish(mode);

  // Hover facing east (the X500 policy's heading), estimates fresh each step as the estimator leaves them.
  msg::vehicle_attitude_s att{};
  att.q[0] = att.q[3] = std::sqrt(0.5f);
  msg::vehicle_local_position_s lpos{};
  lpos.z = -1.f;
  lpos.xy_valid = lpos.z_valid = lpos.v_xy_valid = lpos.v_z_valid = true;
  msg::vehicle_angular_velocity_s w{};
  auto publish_inputs_only = [&] {
    b->clock.advance_us(1538);
    const uint64_t now = b->clock.now_us();
    att.timestamp = lpos.timestamp = w.timestamp = w.timestamp_sample = now;
    b->topics.vehicle_attitude.publish(att);
    b->topics.vehicle_local_position.publish(lpos);
  };
  auto one_step = [&] {  // the gyro publish triggers the module
    publish_inputs_only();
    b->topics.vehicle_angular_velocity.publish(w);
    b->queue.run_pending();
  };
  for (int i = 0; i < 1000; ++i) one_step();  // warm-up
  const uint32_t before = b->neural.steps();
  double t0 = thread_cpu_ns();
  for (long i = 0; i < o.steps; ++i) one_step();
  const double step_ns = (thread_cpu_ns() - t0) / double(o.steps);
  if (b->neural.fault() != nc::Fault::kNone || b->neural.steps() - before != uint32_t(o.steps))
    throw std::runtime_error(std::string("bench neural: the module stopped flying: ") +
                             nc::fault_reason(b->neural.fault()));
  // The estimate publishes alone (part of the loop above, not the module's work).
  t0 = thread_cpu_ns();
  for (long i = 0; i < o.steps; ++i) publish_inputs_only();
  const double inputs_ns = (thread_cpu_ns() - t0) / double(o.steps);
  // Inference alone, on a second interpreter over the same model.
  alignas(16) static uint8_t arena[nc::NeuralControl::kArenaBytes];
  nn::Interpreter interp;
  if (interp.init(b->neural.model(), arena, sizeof arena, &err) != nn::Status::kOk)
    throw std::runtime_error(err.message);
  volatile float sink = 0;
  t0 = thread_cpu_ns();
  for (long i = 0; i < o.steps; ++i) {
    float* in = interp.input_f32(0);
    for (int k = 0; k < 15; ++k) in[k] = b->neural.last_report().observation[k];
    interp.invoke();
    sink = sink + interp.output_f32(0)[0];
  }
  const double infer_ns = (thread_cpu_ns() - t0) / double(o.steps);
  const double module_ns = step_ns - inputs_ns;
  if (o.json) {
    print_json({{"policy", source},
                {"steps", o.steps},
                {"step_ns", json_num(step_ns, 1)},
                {"module_step_ns", json_num(module_ns, 1)},
                {"inference_ns", json_num(infer_ns, 1)},
                {"step_over_inference", json_num(module_ns / infer_ns, 3)}});
  } else {
    std::printf("nnfc bench neural: %s, %ld steps (thread CPU time)\n", source.c_str(), o.steps);
    std::printf("  whole step (estimate publishes + gyro publish + neural_control): %8.1f ns\n", step_ns);
    std::printf("  neural_control step alone:                                      %8.1f ns\n", module_ns);
    std::printf("  inference alone (Interpreter::invoke):                          %8.1f ns\n", infer_ns);
    std::printf("  module step / inference: %.2f\n", module_ns / infer_ns);
  }
  return 0;
}

RegisterBench reg{"neural", "Host time of a whole neural control step vs the policy's inference alone",
                  [](CLI::App& sub) -> RunFn {
                    auto o = std::make_shared<Options>();
                    sub.add_option("--policy", o->policy, "policy (.tflite); default: the compiled-in one");
                    sub.add_option("--steps", o->steps, "steps per measurement")->check(CLI::Range(1000L, 100000000L));
                    sub.add_flag("--json", o->json, "one JSON line");
                    return [o] { return run(*o); };
                  }};

}  // namespace
}  // namespace nnfc::cli
