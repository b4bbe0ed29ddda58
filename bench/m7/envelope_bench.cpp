// Instructions of the neural mode's safety envelope alone (firmware/modules/neural_control/envelope.h)
// on the emulated M7 (bench/m7/insn_count.h): one control step's check_state (before inference) and
// check_command (after), as neural_control calls them. Regions: 0 = empty pair; 1..3 = steps on a flying
// state (1 m up, moving, tilted, rotating) so that every check runs; 4..6 = steps on the slowest path
// (as 1..3, plus a descent the command already reverses, and the thrust outside the band, timing).
#include <stdint.h>

#include "bench.h"
#include "console.h"
#include "core/airframe.h"
#include "core/params.h"
#include "modules/neural_control/envelope.h"
#include "modules/neural_control/neural_control_params.h"

namespace nc = nnfc::neural_control;
namespace con = nnfc::m7::console;

namespace {
nnfc::core::Params g_params;
nnfc::core::Airframe g_airframe;
nc::Envelope g_env;
volatile float g_in[16];  // the inputs, opaque to the compiler
}  // namespace

int main() {
  const float arms[4][2] = {{0.174f, 0.174f}, {-0.174f, -0.174f}, {0.174f, -0.174f}, {-0.174f, 0.174f}};
  g_airframe.num_motors = 4;
  for (int i = 0; i < 4; ++i) {
    g_airframe.motors[i].max_thrust = 20.f;
    g_airframe.motors[i].position[0] = arms[i][0];
    g_airframe.motors[i].position[1] = arms[i][1];
  }
  g_airframe.mass = 1.656f;
  g_airframe.inertia[0] = g_airframe.inertia[1] = 0.0139f;
  g_airframe.inertia[2] = 0.0246f;
  if (g_params.add(nc::kParams) != nnfc::core::ParamResult::Ok) {
    con::write("envelope_bench: parameters refused\n");
    return 1;
  }
  g_env.configure(g_params, g_airframe);
  g_env.reset(0.f);
  const float init[16] = {0.9962f, 0.0436f, 0.0523f, 0.01f, 0.3f,  -0.2f, -1.0f, 0.8f,
                          -0.4f,   0.1f,    0.5f,    -0.3f, 0.05f, 4.1f,  4.3f,  3.9f};
  for (int i = 0; i < 16; ++i) g_in[i] = init[i];
  bench_begin();
  bench_end();
  int faults = 0;
  auto run = [&](nc::Envelope& env, const float* in) {
    for (int step = 0; step < 3; ++step) {
      float q[4], pos[3], vel[3], rates[3], thrust[4];
      for (int i = 0; i < 4; ++i) q[i] = in[i];
      for (int i = 0; i < 3; ++i) pos[i] = in[4 + i], vel[i] = in[7 + i], rates[i] = in[10 + i];
      thrust[0] = in[13], thrust[1] = in[14], thrust[2] = in[15], thrust[3] = in[13];
      const float sp[3] = {0.f, 0.f, -1.f};
      bench_begin();
      nc::Fault f = env.check_state(q, vel, rates, 1.f / 650.f);
      if (f == nc::Fault::kNone) f = env.check_command(pos, vel, sp, thrust, 1.f / 650.f);
      bench_end();
      if (f != nc::Fault::kNone) ++faults;
    }
  };
  float in[16];
  for (int i = 0; i < 16; ++i) in[i] = g_in[i];
  run(g_env, in);
  // The slowest path: descending at 5 cm/s under 8 N per motor (the command turns the descent within the
  // reaction time) with NN_THR_MAX at 1 x hover (outside the band: the timer runs).
  if (g_params.set("NN_THR_MAX", 1.f) != nnfc::core::ParamResult::Ok) {
    con::write("envelope_bench: NN_THR_MAX refused\n");
    return 1;
  }
  g_env.configure(g_params, g_airframe);
  g_env.reset(0.f);
  in[9] = 0.05f;
  in[13] = in[14] = in[15] = 8.f;
  run(g_env, in);
  if (faults) {
    con::write("envelope_bench: the flying state failed a check: the regions did not run every check\n");
    return 1;
  }
  con::write("bench: envelope_steps=6\n");
  return 0;
}
