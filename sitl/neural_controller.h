// Host-only glue (SITL, tests, `nnfc fly --controller neural`): adds the neural module to a Sitl and
// registers its flight mode with the commander by name ("neural"), loads and verifies the policy (--policy FILE, or the
// compiled-in default), times inference with the thread's CPU clock for the report (lockstep time does not move during
// a step), and has NN_INF_BUDGET_US judged on the modeled time on the target (inference_cost.h), so that no SITL flight
// depends on host timing.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "export/tflite_file.h"
#include "modules/neural_control/neural_control.h"
#include "sitl/controllers.h"
#include "sitl/sitl.h"

namespace nnfc::neural_control {

// core::Clock over CLOCK_THREAD_CPUTIME_ID.
struct ThreadCpuClock final : core::Clock {
  uint64_t now_us() const override;
};

struct NeuralSitl {
  exporter::AlignedFile file;  // the policy file (--policy), 16-byte aligned
  const uint8_t* policy_data = nullptr;
  size_t policy_size = 0;
  std::string policy_source;
  ThreadCpuClock cpu_clock;
  std::unique_ptr<NeuralControl> module;
  int mode_id = -1;
};

// Adds the module (after the board's own modules, so it runs after the commander in each step) and
// registers the "neural" mode. policy_file "" = the compiled-in default. Throws std::runtime_error
// naming the file and the problem if the policy cannot be read or verified.
std::shared_ptr<NeuralSitl> add_neural_controller(sitl::Sitl& sitl, const std::string& policy_file);

// The `nnfc fly --controller neural` entry (registered in the controller registry).
sitl::PreparedController prepare_neural_controller(sitl::Sitl& sitl, const sitl::ControllerOptions& options);

}  // namespace nnfc::neural_control
