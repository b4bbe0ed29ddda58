// The neural module's setup half: start, policy loading and checks, parameters, the mode's status. It
// runs at start, at a parameter change or a policy switch, never per control step, so the microcontroller
// build compiles it for size (CMakeLists.txt); run() and step() stay in neural_control.cpp at -O2.
#include <string.h>

#include "core/text_builder.h"
#include "modules/neural_control/inference_cost.h"
#include "modules/neural_control/neural_control.h"
#include "modules/neural_control/neural_control_params.h"

namespace nnfc::neural_control {
namespace {
void set_error(nn::Error* e, nn::Status s, const char* text) {
  if (!e) return;
  e->status = s;
  core::TextBuilder(e->message, sizeof e->message).put(text);
}
}  // namespace

bool NeuralControl::init() {
  if (ctx_.params.add(kParams) != core::ParamResult::Ok) return false;
  auto& t = ctx_.topics;
  angvel_sub_.subscribe(t.vehicle_angular_velocity);
  att_sub_.subscribe(t.vehicle_attitude);
  lpos_sub_.subscribe(t.vehicle_local_position);
  traj_sub_.subscribe(t.trajectory_setpoint);
  mode_sub_.subscribe(t.vehicle_control_mode);
  update_params();
  return t.vehicle_control_mode.register_callback(mode_watch_) && trigger_on(t.vehicle_angular_velocity);
}

void NeuralControl::ModeWatch::on_publish() {
  const msg::vehicle_control_mode_s& m = owner->ctx_.topics.vehicle_control_mode.latest();
  if (!(m.flag_armed && m.nav_state == owner->mode_id_)) owner->mode_left_ = true;
}

void NeuralControl::publish_status() {
  if (mode_id_ < 0) return;  // no mode to report on yet
  msg::mode_status_s s{};
  s.timestamp = ctx_.clock.now_us();
  s.nav_state = static_cast<uint8_t>(mode_id_);
  const char* why = entry_check();
  s.ready = why == nullptr;
  s.fault = fault_ != Fault::kNone;
  s.min_height = envelope_.min_height();
  const char* reason = s.fault ? fault_reason(fault_) : why ? why : "";
  core::TextBuilder(s.reason, sizeof s.reason).put(reason);
  ctx_.topics.mode_status.publish(s);
}

const nn::ModelBase& NeuralControl::no_model() {
  static constexpr nn::ModelBase kNone{nn::detail::ModelState{}};
  return kNone;
}

bool NeuralControl::load_model(const void* data, size_t size, nn::Error* error) {
  model_ok_ = false;
  model_ = &no_model();
  nn::Error local;
  nn::Error* err = error ? error : &local;
  nn::ModelBase* slot = slots_[0].get();
  if (!slot) {
    set_error(err, nn::Status::kTooLarge,
              "this build opens no policy at run time (NNFC_NEURAL_MAX_TENSORS is 0): its policy is prepared at "
              "build time");
    return false;
  }
  if (slot->open(data, size, err) != nn::Status::kOk) {
    publish_status();
    return false;
  }
  return use_model(*slot, err);
}

bool NeuralControl::fits(const nn::ModelBase& model, PolicyInfo* info, nn::Error* err) const {
  char detail[sizeof err->message];
  if (check_policy_model(model, info, detail, sizeof detail)) {
    set_error(err, nn::Status::kBadTensor, detail);
    return false;
  }
  if (model.arena_bytes() > kArenaBytes) {
    set_error(err, nn::Status::kArenaTooSmall, "model needs a larger arena than NNFC_NEURAL_ARENA_BYTES");
    return false;
  }
  return true;
}

bool NeuralControl::use_model(const nn::ModelBase& model, nn::Error* error) {
  model_ok_ = false;
  model_ = &no_model();
  nn::Error local;
  nn::Error* err = error ? error : &local;
  if (fits(model, &policy_, err) && interp_.init(model, arena_, sizeof arena_, err) == nn::Status::kOk) {
    model_ = &model;
    model_ok_ = true;
    if (model_time_) modeled_inference_us_ = neural_control::modeled_inference_us(model);
  }
  publish_status();  // ready or not: the commander's entry check follows
  return model_ok_;
}

void NeuralControl::model_inference_time() {
  model_time_ = true;
  if (model_ok_) modeled_inference_us_ = neural_control::modeled_inference_us(*model_);
}

bool NeuralControl::switch_model(const void* data, size_t size, nn::Error* error) {
  nn::Error local;
  nn::Error* err = error ? error : &local;
  nn::ModelBase* spare = slots_[0].get() == model_ ? slots_[1].get() : slots_[0].get();
  if (!spare) {
    set_error(err, nn::Status::kTooLarge, "this build opens no policy at run time (NNFC_NEURAL_MAX_TENSORS is 0)");
    return false;
  }
  if (active_) {
    set_error(err, nn::Status::kBadArgument, "the neural mode is flying: switch policies outside it");
    return false;
  }
  PolicyInfo info;
  if (spare->open(data, size, err) != nn::Status::kOk || !fits(*spare, &info, err)) return false;
  return use_model(*spare, err);  // binds it (the same checks pass again)
}

const char* NeuralControl::entry_check() const {
  if (!model_ok_) return "no verified policy model loaded";
  if (ctx_.airframe.num_motors != kActionSize) return "the policy drives 4 motors; the airframe has another count";
  for (int i = 0; i < kActionSize; ++i)
    if (!(ctx_.airframe.motors[i].max_thrust > 0)) return "airframe motor max_thrust must be > 0";
  return nullptr;
}

void NeuralControl::update_params() {
  const core::Params& p = ctx_.params;
  param_generation_ = p.generation();
  auto v = [&](const char* name) { return p.get(p.find(name)); };
  envelope_.configure(p, ctx_.airframe);
  inference_budget_us_ = static_cast<uint32_t>(v("NN_INF_BUDGET_US"));
  thr_mdl_fac_ = v("THR_MDL_FAC");
  yaw_slew_ = v("NN_YAW_SLEW") * (core::kPi / 180.f);
  extf_k_ = v("NN_EXTF_K");
  extf_tilt_ = v("NN_EXTF_TILT");
  publish_status();  // NN_MIN_HGT may have changed
}

}  // namespace nnfc::neural_control
