// The paper's test mission (PX4 fork module mc_nn_testing; CONVENTIONS.md): trajectory_setpoint at 10 Hz,
// yaw 0; hold (0, 0, -alt) for T, then the corners (d, d), (d, -d), (-d, -d), (-d, d) (reverse order with
// NN_TEST_CLK = 0), T each, then (0, 0, -alt) again; finished after 6T. Started by vehicle_command
// MISSION_START (acknowledged); publishes only while the active mode takes external setpoints
// (vehicle_control_mode.flag_external_setpoint), its timeline running on regardless. Reports progress in
// mission_status.
#pragma once
#include "core/context.h"

namespace nnfc::setpoint_square {

// The setpoint position (NED) at time t (s) since the start: pure, for the module and its tests.
// segment_out: 0 start hold, 1..4 corners, 5 final hold (also after 6T).
void square_setpoint(float t, float d, float period, float altitude, bool clockwise, float pos[3], int* segment_out);

class SetpointSquare final : public core::WorkItem {
 public:
  static constexpr uint64_t kIntervalUs = 100000;  // 10 Hz
  explicit SetpointSquare(core::Context& ctx) : core::WorkItem(ctx.queue), ctx_(ctx) {}
  bool init();
  void run() override;
  bool running() const { return running_; }
  bool finished() const { return finished_; }

 private:
  struct Inbox final : core::PublishCallback {
    SetpointSquare* owner = nullptr;
    bool start_requested = false;
    msg::vehicle_command_s cmd{};
    void on_publish() override;
  };
  core::Context& ctx_;
  Inbox inbox_;
  core::Subscription<msg::vehicle_control_mode_s> mode_sub_;
  bool running_ = false, finished_ = false;
  uint64_t start_ = 0, next_publish_ = 0;
  core::IntervalGate status_gate_;
};

}  // namespace nnfc::setpoint_square
