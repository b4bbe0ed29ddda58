// The neural controller (PX4 mc_nn_control's job): on every vehicle_angular_velocity publish while the
// neural flight mode is active, build the 15 observations from the latest vehicle_attitude,
// vehicle_local_position and trajectory_setpoint, check them, run the policy, map its 4 actions to
// normalized motor commands and publish actuator_motors and neural_control. A failed check (Fault) is
// latched until the mode is entered again: the module stops publishing motor commands and reports the
// fault on mode_status, on which the commander falls back to position mode at its next run.
// The module and the commander talk only through topics: the board registers the mode by name
// (Commander::register_external_mode) and hands the id to set_mode_id(); the module then publishes the
// mode's readiness, height floor and faults (mode_status), acts while vehicle_control_mode carries the
// id, and takes the envelope's floor from home_position when it enters the mode.
// Setpoint: the mission's trajectory_setpoint while recent (0.5 s); without one, the position and heading
// where the mode was entered; after setpoints stop, the last one. The observation is expressed in the
// setpoint heading's frame, so any policy (trained to hold ENU yaw 0) follows trajectory_setpoint.yaw.
#pragma once
#include <stddef.h>
#include <math.h>
#include <stdint.h>

#include "core/context.h"
#include "modules/neural_control/envelope.h"
#include "modules/neural_control/neural_fault.h"
#include "modules/neural_control/observation.h"
#include "modules/neural_control/policy_model.h"
#include "nn/nn.h"

// Capacities, set per build by CMake (PUBLIC defines, so every user agrees on the class layout).
// Arena for the policy's activations: 64 KiB on the host (any policy SITL may load), 512 B on the
// microcontroller (the X500 policies need 384 B). Tables of a model opened at run time (load_model):
// 64 tensors / 32 operators on the host; none on the microcontroller, whose policy is prepared at build
// time (firmware/nn/prepare: its tables are constants in flash) and bound with use_model().
#ifndef NNFC_NEURAL_ARENA_BYTES
#define NNFC_NEURAL_ARENA_BYTES 512
#endif
#ifndef NNFC_NEURAL_MAX_TENSORS
#define NNFC_NEURAL_MAX_TENSORS 0
#endif
#ifndef NNFC_NEURAL_MAX_OPERATORS
#define NNFC_NEURAL_MAX_OPERATORS 0
#endif

namespace nnfc::neural_control {

// How long a setpoint stays usable. (The estimates' staleness limits are the topics' own kStaleAfterUs,
// the same the commander checks.)
inline constexpr uint64_t kSetpointTimeoutUs = 500000;

// Storage for a model opened at run time; none when the build's capacity is 0.
template <size_t T, size_t O>
struct ModelSlot {
  nn::SizedModel<T, O> model;
  nn::ModelBase* get() { return &model; }
};
template <>
struct ModelSlot<0, 0> {
  nn::ModelBase* get() { return nullptr; }
};

class NeuralControl final : public core::WorkItem {
 public:
  static constexpr size_t kArenaBytes = NNFC_NEURAL_ARENA_BYTES;
  static constexpr size_t kMaxTensors = NNFC_NEURAL_MAX_TENSORS;
  static constexpr size_t kMaxOperators = NNFC_NEURAL_MAX_OPERATORS;

  explicit NeuralControl(core::Context& ctx)
      : core::WorkItem(ctx.queue), ctx_(ctx), timing_(&ctx.clock), model_(&no_model()) {
    mode_watch_.owner = this;
  }
  // Adds the parameters, subscribes, triggers on vehicle_angular_velocity. False if the parameters clash.
  bool init();
  // Opens and verifies a policy (read in place: `data` must stay valid, 16-byte aligned) into the
  // module's tables (kMaxTensors / kMaxOperators). On failure the module has no model (the neural mode
  // refuses entry) and *error says why.
  bool load_model(const void* data, size_t size, nn::Error* error = nullptr);
  // Binds a model verified elsewhere (a prepared constant, or one the caller opened); it must outlive
  // the module. The same policy checks as load_model.
  bool use_model(const nn::ModelBase& model, nn::Error* error = nullptr);
  // Switches to another policy (read in place, as load_model) after the same checks, opened into the
  // tables the flying policy does not use: on any failure the policy flying now stays and *error says
  // why. Refused while the neural mode flies (a policy never changes mid-flight).
  bool switch_model(const void* data, size_t size, nn::Error* error = nullptr);
  bool model_ok() const { return model_ok_; }
  // nullptr when the mode may be entered as far as the module is concerned, else why not (what
  // mode_status.ready and .reason say).
  const char* entry_check() const;
  const PolicyInfo& policy() const { return policy_; }
  const nn::ModelBase& model() const { return *model_; }

  // The neural mode's nav_state id (Commander::register_external_mode's result); the module acts while
  // vehicle_control_mode has it and is armed, and publishes the mode's mode_status under it. -1: never.
  void set_mode_id(int id) {
    mode_id_ = id;
    publish_status();
  }
  int mode_id() const { return mode_id_; }
  // Clock that times inference and the whole step (default: the board clock). Boards with lockstep
  // time can pass a real one so the timings mean something.
  void set_timing_clock(const core::Clock& clock) { timing_ = &clock; }
  // The inference time NN_INF_BUDGET_US is judged on: 0 (default) measures each invoke with the timing
  // clock (the Cortex-M7 build: the real time on the target); > 0 is a fixed modeled time on the target
  // (SITL: inference_cost.h), so that host timing noise never fires the failsafe. The reported
  // inference_time stays the measured one.
  void set_modeled_inference_us(uint32_t us) { modeled_inference_us_ = us; }
  uint32_t modeled_inference_us() const { return modeled_inference_us_; }
  // The modeled time of inference_cost.h for the policy flying now, kept up to date on every switch
  // (an uploaded policy of another size gets its own figure).
  void model_inference_time();

  Fault fault() const { return fault_; }
  bool active() const { return active_; }
  uint32_t steps() const { return steps_; }  // control steps that published motor commands
  const msg::neural_control_s& last_report() const { return report_; }
  const Envelope& envelope() const { return envelope_; }
  // The envelope's floor (NN_MIN_HGT, m above the takeoff point); the mode refuses entry below it.
  float min_height() const { return envelope_.min_height(); }

  void run() override;

 private:
  // Notes every switch away from the mode, so that an entry is seen even when the switch away and back
  // both happen between two runs.
  struct ModeWatch final : core::PublishCallback {
    NeuralControl* owner = nullptr;
    void on_publish() override;
  };

  static const nn::ModelBase& no_model();  // what model() returns before a model is bound
  // The policy checks and the arena: false with *err set when `model` cannot fly here.
  bool fits(const nn::ModelBase& model, PolicyInfo* info, nn::Error* err) const;
  void update_params();
  // mode_status for the commander: readiness (entry_check), the floor NN_MIN_HGT, the latched fault.
  void publish_status();
  Fault step(uint64_t now, const msg::vehicle_angular_velocity_s& angvel);

  core::Context& ctx_;
  const core::Clock* timing_;
  ModelSlot<kMaxTensors, kMaxOperators> slots_[2];  // the flying policy's tables and a spare (switch_model)
  const nn::ModelBase* model_;
  nn::Interpreter interp_;
  alignas(16) uint8_t arena_[kArenaBytes];
  bool model_ok_ = false;
  PolicyInfo policy_;

  core::Subscription<msg::vehicle_angular_velocity_s> angvel_sub_;
  core::Subscription<msg::vehicle_attitude_s> att_sub_;
  core::Subscription<msg::vehicle_local_position_s> lpos_sub_;
  core::Subscription<msg::trajectory_setpoint_s> traj_sub_;
  core::Subscription<msg::vehicle_control_mode_s> mode_sub_;
  ModeWatch mode_watch_;

  uint32_t param_generation_ = 0;
  Envelope envelope_;
  uint32_t inference_budget_us_ = 1000;
  uint32_t modeled_inference_us_ = 0;
  bool model_time_ = false;  // model_inference_time(): recompute modeled_inference_us_ per policy
  float thr_mdl_fac_ = 0.f;

  int mode_id_ = -1;
  bool active_ = false;
  bool mode_left_ = false;  // the control mode left the neural mode since the last run (ModeWatch)
  uint64_t entered_at_ = 0;
  uint64_t last_step_at_ = 0;
  float home_z_ = NAN;         // NED z of home_position at entry; NAN without one (no floor check)
  float hold_[3] = {0, 0, 0};  // NED: entry position, then the last setpoint used
  float hold_yaw_ = 0;         // rad, NED heading: at entry, then toward the setpoint yaw (NN_YAW_SLEW)
  float yaw_slew_ = 0;         // rad/s
  float extf_k_ = -1;          // NN_EXTF_K: < 0 the policy's (PolicyInfo::extf_k), 0 off
  float extf_tilt_ = -1;       // NN_EXTF_TILT: < 0 the policy's (PolicyInfo::extf_tilt), 0 off
  TiltRate tilt_rate_;         // the tilt's turn (observation.h), reset at entry (dt 0)
  Fault fault_ = Fault::kNone;
  uint32_t steps_ = 0;
  msg::neural_control_s report_{};
};

}  // namespace nnfc::neural_control
