// The commander: arming (pre-arm checks: fresh estimates, and whatever the mode's entry_check demands,
// e.g. a loaded and verified model), flight modes from a registry, mode switching at any time, failsafe
// to position mode (land where position is refused, descend where land is too), descend whenever a mode
// that needs a position loses it (position mode again when it is back), land detection and auto-disarm. vehicle_command
// in (every one answered with a vehicle_command_ack: accepted, or refused with the reason), vehicle_status and
// vehicle_control_mode out.
//
// Adding a flight mode: implement FlightMode and call register_mode() before the flight; its id is the
// registry index (nav_state) and DO_SET_MODE takes it in param1. Nothing else in the commander changes.
// A mode that another module flies (the neural mode) is registered by name with register_external_mode():
// that module and the commander then talk only through topics (mode_status in, vehicle_control_mode and
// home_position out; external_mode.h).
#pragma once
#include "core/context.h"
#include "modules/commander/builtin_modes.h"
#include "modules/commander/commander_params.h"
#include "modules/commander/external_mode.h"
#include "modules/commander/flight_mode.h"

namespace nnfc::commander {

class Commander final : public core::WorkItem {
 public:
  static constexpr int kMaxModes = 12;
  static constexpr int kMaxExternalModes = 4;
  static constexpr int kPositionMode = 0, kTakeoffMode = 1, kLandMode = 2, kOffboardMode = 3, kDescendMode = 4;

  explicit Commander(core::Context& ctx);
  bool init();
  void run() override;

  // Returns the new mode's id, or -1 (registry full, or a mode of that name exists).
  int register_mode(FlightMode& mode);
  // A mode flown by another module, known to the commander by its name and, once registered, its id: the
  // module publishes mode_status with that id (readiness, height floor, faults) and acts while
  // vehicle_control_mode carries it. The id, or -1 (registry full, name taken or longer than 15).
  int register_external_mode(const char* name, const ModeFlags& flags = ModeFlags::flown_by_module());
  int mode_id(const char* name) const;
  int mode_count() const { return mode_count_; }
  const FlightMode& mode(int id) const { return *modes_[id]; }
  int current_mode() const { return current_; }
  bool armed() const { return armed_; }
  bool landed() const { return landed_; }

 private:
  struct CommandInbox final : core::PublishCallback {
    static constexpr int kSize = 16;
    Commander* owner = nullptr;
    msg::vehicle_command_s ring[kSize];
    int head = 0, count = 0;
    uint32_t dropped = 0;
    void on_publish() override;
  };
  // Hands every mode_status to the external mode whose id it carries (several modules may publish in
  // one step; the topic keeps only the latest).
  struct StatusInbox final : core::PublishCallback {
    Commander* owner = nullptr;
    void on_publish() override;
  };

  void handle(const msg::vehicle_command_s& cmd);
  void ack(const msg::vehicle_command_s& cmd, uint8_t result, const char* reason);
  // nullptr on success, else the reason; failsafe=true marks the switch as a failsafe.
  const char* switch_mode(int id, bool failsafe, const char* failsafe_reason);
  const char* prearm_check();
  void fill_inputs(ModeInputs& in, uint64_t now);
  void update_land_detector(uint64_t now);
  void disarm(uint64_t now);
  void publish_status(uint64_t now);
  void update_params();

  core::Context& ctx_;
  CommandInbox inbox_;
  StatusInbox status_inbox_;
  Settings settings_;  // the parameters, read when they change
  int param_index_[sizeof kParams / sizeof kParams[0]] = {};
  uint32_t param_generation_ = 0;
  PositionMode position_mode_;
  TakeoffMode takeoff_mode_{settings_};
  LandMode land_mode_{settings_};
  OffboardMode offboard_mode_{settings_};
  DescendMode descend_mode_{settings_};
  ExternalMode external_[kMaxExternalModes];
  int external_id_[kMaxExternalModes] = {};
  int external_count_ = 0;
  FlightMode* modes_[kMaxModes] = {};
  int mode_count_ = 0;
  int current_ = kPositionMode;

  core::Subscription<msg::vehicle_local_position_s> lpos_sub_;
  core::Subscription<msg::vehicle_attitude_s> att_sub_;
  core::Subscription<msg::vehicle_angular_velocity_s> angvel_sub_;
  core::Subscription<msg::trajectory_setpoint_s> traj_sub_;
  core::Subscription<msg::vehicle_thrust_setpoint_s> thrust_sub_;
  msg::vehicle_local_position_s lpos_{};
  msg::vehicle_attitude_s att_{};
  msg::vehicle_angular_velocity_s angvel_{};
  msg::trajectory_setpoint_s traj_{};

  bool armed_ = false;
  bool landed_ = true;
  bool failsafe_ = false;
  bool status_dirty_ = true;
  uint64_t armed_time_ = 0, mode_time_ = 0, landed_candidate_since_ = 0, landed_since_ = 0;
  bool took_off_ = false;
  float home_[3] = {0, 0, 0};
  float takeoff_alt_ = 0;
  float hover_thrust_ = 0.5f;  // normalized, from the airframe
  // Descend because the position estimate was lost: back to position mode once it is fresh again for
  // kPositionBackUs (not on one stray sample).
  static constexpr uint64_t kPositionBackUs = 200000;  // 20 estimates at 100 Hz
  bool descending_for_position_ = false;
  uint64_t position_changed_at_ = 0;  // when local_position_fresh last changed (0: not seen yet)
  bool position_was_fresh_ = false;
  char failsafe_reason_[48] = "";
  core::IntervalGate setpoint_gate_, status_gate_;
};

}  // namespace nnfc::commander
