#include "sitl/neural_controller.h"

#include <time.h>

#include <stdexcept>

#include "modules/neural_control/default_policy.h"

namespace nnfc::neural_control {

uint64_t ThreadCpuClock::now_us() const {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000u + static_cast<uint64_t>(ts.tv_nsec) / 1000u;
}

std::shared_ptr<NeuralSitl> add_neural_controller(sitl::Sitl& sitl, const std::string& policy_file) {
  auto r = std::make_shared<NeuralSitl>();
  if (policy_file.empty()) {
    const PolicyBlob p = default_policy();
    if (p.size == 0) throw std::runtime_error("neural: this build has no compiled-in policy; pass --policy FILE");
    r->policy_data = p.data;
    r->policy_size = p.size;
    r->policy_source = std::string("compiled-in ") + p.source;
  } else {
    r->file = exporter::read_tflite(policy_file);
    r->policy_data = r->file.data();
    r->policy_size = r->file.size();
    r->policy_source = policy_file;
  }
  r->module = std::make_unique<NeuralControl>(sitl.context());
  if (!r->module->init()) throw std::runtime_error("neural_control: parameters clash with another module's");
  nn::Error err;
  if (!r->module->load_model(r->policy_data, r->policy_size, &err))
    throw std::runtime_error(r->policy_source + ": not a usable policy: " + err.message);
  if (const char* why = r->module->entry_check()) throw std::runtime_error(r->policy_source + ": " + why);
  r->mode_id = sitl.commander().register_external_mode("neural");
  if (r->mode_id < 0) throw std::runtime_error("neural: the commander refused the mode (registry full or name taken)");
  r->module->set_mode_id(r->mode_id);
  r->module->set_timing_clock(r->cpu_clock);
  // The budget is judged on the target's modeled time, not the host's (inference_cost.h).
  r->module->model_inference_time();
  return r;
}

sitl::PreparedController prepare_neural_controller(sitl::Sitl& sitl, const sitl::ControllerOptions& options) {
  return sitl::PreparedController{"neural", add_neural_controller(sitl, options.policy)};
}

namespace {
const sitl::RegisterController kRegister{
    {"neural", "neural policy (neural_control module; --policy FILE or the compiled-in default)",
     prepare_neural_controller}};
}  // namespace

}  // namespace nnfc::neural_control
