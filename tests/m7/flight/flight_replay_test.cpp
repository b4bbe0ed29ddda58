// The flight image's input source in the replay test (firmware/boards/cortex_m7/flight/flight_input.h;
// the board's main.cpp runs it): the flight firmware on the emulated Cortex-M7 replays the SITL flight
// recorded in tests/m7/data/sitl_x500_neural_square.nnfcseq (embedded into the image): at every record it must
// publish motor commands exactly when the host build did, be in the same flight mode and arming state,
// and its commands must agree with the host's within kTolerance; the logger's RAM log must be a ULog
// that lost no message. Exits 0 or 1.
//
// Tolerance: both builds run the same float32 code, but GCC contracts a*b+c into fused multiply-adds
// on the M7 (not on the x86-64 host), the M7 uses its own FULLY_CONNECTED kernel (bias first, fused),
// and newlib's and glibc's sinf/cosf/atan2f may differ in the last ulp: rounding differences of ~1e-7
// per operation. The replay is open loop (recorded inputs, no feedback through a simulator), so they
// do not grow through the flight's dynamics, only through the firmware's own state (estimator,
// integrators, filters). Measured on the recorded SITL flight: worst 2.4e-7 of maximum thrust (about
// 5 uN of a 20 N motor; earlier recordings 4.3e-7, and 1.04e-6 of the command). 1e-5 leaves an order of
// magnitude for other compilers and flags, while any real divergence (a different branch, a lost
// message, a wrong kernel or plan) shows as 1e-3 or more.
// Commands are compared as thrust, in units of the motor's maximum thrust, through the firmware's own
// thrust curve (fl::thrust_fraction; the x500's THR_MDL_FAC = 1 makes it the square of the command: rotor
// speed proportional to the command). Near idle the command is then the
// square root of the thrust, whose slope has no bound: a 1.5e-8 N difference in thrust showed as 2.7e-5
// of command when the cascade brought a motor to idle, while above half thrust the two measures agree
// within a factor of two.
// The M7 runs the policy as prepared at build time (nn/prepare), the host opens the file at run time:
// the comparison also covers that the prepared plan is the opened one.
#include <math.h>

#include "console.h"
#include "flight/flight_input.h"
#include "flight_expected.h"
#include "flight_replay.h"

namespace con = nnfc::m7::console;
namespace fl = nnfc::m7_flight;

extern "C" const unsigned char sitl_sequence[];
extern "C" const unsigned int sitl_sequence_len;

namespace {
constexpr float kTolerance = 1e-5f;

uint32_t g_step = 0, g_steps = 0;
uint32_t g_mismatches = 0, g_compared = 0, g_neural_compared = 0;
float g_worst = 0;
uint32_t g_worst_step = 0;
bool g_failed = false;  // a record could not be read

void compare(uint32_t i, const fl::StepResult& r) {
  const fl::ExpectedStep& e = fl::kExpected[i];
  bool ok =
      (r.motors_published ? 1 : 0) == e.motors_published && r.nav_state == e.nav_state && (r.armed ? 1 : 0) == e.armed;
  if (ok && r.motors_published) {
    ++g_compared;
    if (int(r.nav_state) == fl::neural_mode_id()) ++g_neural_compared;
    for (int k = 0; k < 4; ++k) {
      const bool both_off = r.motors[k] != r.motors[k] && e.motors[k] != e.motors[k];  // NaN: motor off
      const float d = both_off ? 0.f : fabsf(fl::thrust_fraction(r.motors[k]) - fl::thrust_fraction(e.motors[k]));
      if (!(d <= kTolerance)) ok = false;
      if (d > g_worst || d != d) g_worst = d, g_worst_step = i;
    }
  }
  if (!ok && g_mismatches++ < 5) {
    con::write("  FAIL step ");
    con::write_int(i);
    con::write(": M7 mode ");
    con::write_int(r.nav_state);
    con::write(r.armed ? " armed" : " disarmed");
    con::write(r.motors_published ? " motors " : " no motors ");
    for (int k = 0; k < 4; ++k) con::write_float(r.motors[k], 7), con::write(" ");
    con::write("| host mode ");
    con::write_int(e.nav_state);
    con::write(e.armed ? " armed" : " disarmed");
    con::write(e.motors_published ? " motors " : " no motors ");
    for (int k = 0; k < 4; ++k) con::write_float(e.motors[k], 7), con::write(" ");
    con::write("\n");
  }
}
}  // namespace

namespace nnfc::m7_flight::input {

bool begin(const char** why) {
  if (!fl::init(sitl_sequence, sitl_sequence_len, why)) return false;
  g_steps = fl::num_steps();
  if (g_steps != fl::kExpectedSteps)
    return *why = "the sequence has a different record count than the host replayed", false;
  return true;
}

bool next() {
  if (g_failed || g_step >= g_steps) return false;
  fl::StepResult r;
  const char* why = nullptr;
  if (!fl::step(&r, &why)) {
    con::write("m7_flight_replay: record ");
    con::write_int(g_step);
    con::write(": ");
    con::write(why);
    con::write("\n");
    g_failed = true;
    return false;
  }
  compare(g_step++, r);
  return true;
}

int end() {
  if (g_failed) return 1;
  const bool neural_ran = fl::neural_steps() == fl::kExpectedNeuralSteps && fl::neural_steps() > 0;
  con::write("m7_flight_replay: ");
  con::write_int(g_steps);
  con::write(" recorded SITL steps, ");
  con::write_int(g_compared);
  con::write(" motor commands compared (");
  con::write_int(g_neural_compared);
  con::write(" from the neural mode), ");
  con::write_int(g_mismatches);
  con::write(" mismatches; worst |M7 - host| thrust / max thrust ");
  con::write_float(g_worst, 3);
  con::write(" at step ");
  con::write_int(g_worst_step);
  con::write("; neural steps ");
  con::write_int(fl::neural_steps());
  con::write(" (host ");
  con::write_int(fl::kExpectedNeuralSteps);
  con::write("); log ");
  con::write_uint(fl::log_bytes());
  con::write(" bytes, ");
  con::write_uint(fl::log_dropped());
  con::write(" messages dropped\n");
  // The log: a ULog file (magic "ULog" 0x01 0x12 0x35, version 1) that lost nothing.
  const uint8_t* log = fl::log_data();
  const bool log_ok = fl::log_bytes() > 16 && log[0] == 'U' && log[1] == 'L' && log[2] == 'o' && log[3] == 'g' &&
                      log[4] == 0x01 && log[5] == 0x12 && log[6] == 0x35 && fl::log_dropped() == 0;
  if (!log_ok) con::write("  FAIL the RAM log is not a complete ULog\n");
  return g_mismatches == 0 && neural_ran && g_neural_compared > 0 && log_ok ? 0 : 1;
}

}  // namespace nnfc::m7_flight::input
