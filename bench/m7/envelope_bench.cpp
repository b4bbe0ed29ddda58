// Instructions of the neural mode's safety envelope alone (firmware/modules/neural_control/envelope.h)
// on the emulated M7 (../shared/tools/m7count): one control step's check_state (before inference) and
// check_command (after), as neural_control calls them, on a flying state (1 m up, moving, tilted,
// rotating) so that every branch of the prediction runs. Regions: 0 = empty pair, 1..3 = steps.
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
  const float init[16] = {0.9962f, 0.0436f, 0.0523f, 0.01f, 0.3f, -0.2f, -1.0f, 0.8f, -0.4f, 0.1f,
                          0.5f, -0.3f, 0.05f, 4.1f, 4.3f, 3.9f};
  for (int i = 0; i < 16; ++i) g_in[i] = init[i];
  bench_begin();
  bench_end();
  int faults = 0;
  for (int step = 0; step < 3; ++step) {
    float q[4], pos[3], vel[3], rates[3], thrust[4];
    for (int i = 0; i < 4; ++i) q[i] = g_in[i];
    for (int i = 0; i < 3; ++i) pos[i] = g_in[4 + i], vel[i] = g_in[7 + i], rates[i] = g_in[10 + i];
    thrust[0] = g_in[13], thrust[1] = g_in[14], thrust[2] = g_in[15], thrust[3] = g_in[13];
    const float sp[3] = {0.f, 0.f, -1.f};
    bench_begin();
    nc::Fault f = g_env.check_state(q, vel, rates, 1.f / 650.f);
    if (f == nc::Fault::kNone) f = g_env.check_command(q, pos, vel, sp, thrust, 1.f / 650.f);
    bench_end();
    if (f != nc::Fault::kNone) ++faults;
  }
  if (faults) {
    con::write("envelope_bench: the flying state failed a check: the regions did not run every check\n");
    return 1;
  }
  con::write("bench: envelope_steps=3\n");
  return 0;
}
