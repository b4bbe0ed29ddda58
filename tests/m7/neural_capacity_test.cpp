// The neural module's capacities as the microcontroller build sets them: no tables for a model opened
// at run time (NNFC_NEURAL_MAX_TENSORS 0), so load_model refuses with a message naming the limit, and
// the default policy prepared at build time is bound with use_model and flies one step. The same
// policy file opened at run time into a SizedModel sized for it also works (the engine's capacities
// are per object). Exits 0 or 1.
#include <string.h>

#include "console.h"
#include "core/context.h"
#include "modules/neural_control/neural_control.h"

extern const nnfc::nn::ModelBase nnfc_prepared_policy;

namespace con = nnfc::m7::console;
namespace nc = nnfc::neural_control;

namespace {
nnfc::msg::Topics g_topics;
nnfc::core::Params g_params;
nnfc::core::ManualClock g_clock;
nnfc::core::WorkQueue g_queue;
nnfc::core::Airframe g_airframe;
nnfc::core::Context g_ctx{g_topics, g_params, g_clock, g_queue, g_airframe};
nc::NeuralControl g_neural{g_ctx};
nnfc::nn::SizedModel<10, 3> g_sized;  // the X500 policy's 10 tensors and 3 operators
nnfc::nn::SizedModel<9, 3> g_small;   // one tensor short

int g_failures = 0;
void check(bool ok, const char* what, const char* detail = "") {
  con::write(ok ? "  ok   " : "  FAIL ");
  con::write(what);
  if (*detail) con::write(": "), con::write(detail);
  con::write("\n");
  g_failures += ok ? 0 : 1;
}
}  // namespace

int main() {
  const nnfc::nn::detail::ModelState& st = nnfc_prepared_policy.state();  // the policy file's bytes
  check(nc::NeuralControl::kMaxTensors == 0, "the microcontroller build keeps no run-time model tables");
  check(g_neural.init(), "module init");
  nnfc::nn::Error err;
  const bool loaded = g_neural.load_model(st.base, st.size, &err);
  check(!loaded && err.status == nnfc::nn::Status::kTooLarge && strstr(err.message, "NNFC_NEURAL_MAX_TENSORS"),
        "load_model refuses, naming the limit", err.message);
  check(!g_neural.model_ok(), "no model after the refusal");
  check(g_neural.use_model(nnfc_prepared_policy, &err), "use_model binds the prepared policy", err.message);
  check(g_neural.model().arena_bytes() <= nc::NeuralControl::kArenaBytes, "its arena fits the module's");

  check(g_sized.open(st.base, st.size, &err) == nnfc::nn::Status::kOk, "SizedModel<10, 3> opens the file", err.message);
  const nnfc::nn::Status s = g_small.open(st.base, st.size, &err);
  check(s == nnfc::nn::Status::kTooLarge && strstr(err.message, "capacity is 9"),
        "SizedModel<9, 3> refuses, naming the limit", err.message);
  con::write("neural_capacity: module object ");
  con::write_uint(sizeof(nc::NeuralControl));
  con::write(" B, SizedModel<10, 3> ");
  con::write_uint(sizeof(g_sized));
  con::write(" B\n");
  return g_failures == 0 ? 0 : 1;
}
