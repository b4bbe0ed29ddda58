// The shipped PX4 policies (../shared/testdata/tflite, embedded at build time) run by the nn engine on
// the emulated Cortex-M7: every policy_golden.json input gives the reference outputs within 1e-5
// (the bound the reference's note gives for float32 engines), and 100 pseudo-random observations per
// policy give the host build's outputs within 1e-5 (policy_expected_gen.cpp, run at build time).
// Exits 0 when all agree, 1 otherwise.
#include <stdint.h>

#include "console.h"
#include "golden.h"
#include "nn/nn.h"
#include "policy_expected.h"

extern "C" {
extern const unsigned char px4_x500_tflite[];
extern const unsigned int px4_x500_tflite_len;
extern const unsigned char px4_fork_tanh_tflite[];
extern const unsigned int px4_fork_tanh_tflite_len;
}

namespace con = nnfc::m7::console;

namespace {
constexpr float kTolerance = 1e-5f;
alignas(16) uint8_t g_arena[4096];
nnfc::nn::Model g_model;  // large (tensor tables): static, not on the stack
nnfc::nn::Interpreter g_interp;

int check_model(const char* name, const unsigned char* data, unsigned int size, const float (*golden)[4]) {
  con::write(name);
  con::write("\n");
  nnfc::nn::Error err;
  if (g_model.open(data, size, &err) != nnfc::nn::Status::kOk) {
    con::write("  FAIL open: ");
    con::write(err.message);
    con::write("\n");
    return 1;
  }
  if (g_interp.init(g_model, g_arena, sizeof g_arena, &err) != nnfc::nn::Status::kOk) {
    con::write("  FAIL init: ");
    con::write(err.message);
    con::write("\n");
    return 1;
  }
  con::write("  arena bytes ");
  con::write_uint(g_model.arena_bytes());
  con::write("\n");
  if (g_model.input(0).num_elements != kGoldenInputSize || g_model.output(0).num_elements != 4) {
    con::write("  FAIL unexpected input/output sizes\n");
    return 1;
  }
  int failures = 0;
  for (int c = 0; c < kGoldenCases; ++c) {
    float* in = g_interp.input_f32(0);
    for (int i = 0; i < kGoldenInputSize; ++i) in[i] = kGoldenInputs[c][i];
    if (g_interp.invoke() != nnfc::nn::Status::kOk) {
      con::write("  FAIL invoke\n");
      return 1;
    }
    const float* out = g_interp.output_f32(0);
    float worst = 0;
    for (int k = 0; k < 4; ++k) {
      float d = out[k] - golden[c][k];
      d = d < 0 ? -d : d;
      worst = d > worst || d != d ? d : worst;
    }
    const bool ok = worst <= kTolerance;
    failures += ok ? 0 : 1;
    con::write(ok ? "  ok   " : "  FAIL ");
    con::write(kGoldenInputNames[c]);
    con::write(":");
    for (int k = 0; k < 4; ++k) {
      con::write(" ");
      con::write_float(out[k]);
    }
    con::write("  max |diff| ");
    con::write_float(worst, 3);
    con::write("\n");
  }
  return failures;
}

// The model opened last by check_model() against the host's outputs on the same observations.
int check_against_host(const PolicyCase* cases) {
  float worst = 0;
  int failures = 0;
  for (int c = 0; c < kPolicyCases; ++c) {
    float* in = g_interp.input_f32(0);
    for (int i = 0; i < kPolicyInputs; ++i) in[i] = cases[c].input[i];
    g_interp.invoke();
    const float* out = g_interp.output_f32(0);
    for (int k = 0; k < kPolicyOutputs; ++k) {
      float d = out[k] - cases[c].output[k];
      d = d < 0 ? -d : d;
      if (!(d <= kTolerance)) ++failures;
      worst = d > worst || d != d ? d : worst;
    }
  }
  con::write(failures ? "  FAIL " : "  ok   ");
  con::write_int(kPolicyCases);
  con::write(" random observations against the host build: max |diff| ");
  con::write_float(worst, 3);
  con::write("\n");
  return failures ? 1 : 0;
}
}  // namespace

int main() {
  int failures =
      check_model("px4_x500_e2e_15088.tflite", px4_x500_tflite, px4_x500_tflite_len, kGolden_px4_x500_e2e_15088);
  failures += failures ? 0 : check_against_host(kX500);
  const int before = failures;
  failures += check_model("px4_fork_e2e_tanh_15248.tflite", px4_fork_tanh_tflite, px4_fork_tanh_tflite_len,
                          kGolden_px4_fork_e2e_tanh_15248);
  failures += failures != before ? 0 : check_against_host(kForkTanh);
  con::write(failures ? "m7_policy_test: FAILED\n" : "m7_policy_test: passed\n");
  return failures ? 1 : 0;
}
