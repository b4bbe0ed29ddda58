// The paper's test mission (PX4 fork module mc_nn_testing; CONVENTIONS.md): trajectory_setpoint at 10 Hz,
// yaw 0; hold (0, 0, -alt) for T, then the corners (d, d), (d, -d), (-d, -d), (-d, d) (reverse order with
// NN_TEST_CLK = 0), T each, then (0, 0, -alt) again; finished after 6T. Started by vehicle_command
// MISSION_START (acknowledged); publishes only while the active mode takes external setpoints
// (vehicle_control_mode.flag_external_setpoint), its timeline running on regardless. Reports progress in
// mission_status.
// NN_TEST_SHAPE = 1 flies a figure-eight instead (a Lissajous curve x = X sin(wt), y = Y sin(2wt) at the
// square's altitude, NN_F8_LOOPS loops of NN_F8_PERIOD s, held at the start for T before and after), published
// at 50 Hz with velocity and acceleration feed-forward. NN_TEST_YAW is the setpoint heading (deg, NED).
#pragma once
#include "core/context.h"

namespace nnfc::setpoint_square {

// The setpoint position (NED) at time t (s) since the start: pure, for the module and its tests.
// segment_out: 0 start hold, 1..4 corners, 5 final hold (also after 6T).
void square_setpoint(float t, float d, float period, float altitude, bool clockwise, float pos[3], int* segment_out);

// The mission as its parameters describe it.
struct Mission {
  enum Shape { kSquare = 0, kFigureEight = 1 };
  int shape = kSquare;
  float d = 0.7f, period = 5.f, altitude = 1.f;
  bool clockwise = true;
  float yaw = 0.f;  // rad, NED heading of every setpoint
  float f8_x = 1.5f, f8_y = 0.75f, f8_period = 6.7f;
  int f8_loops = 2;
  float duration() const { return shape == kFigureEight ? 2.f * period + f8_loops * f8_period : 6.f * period; }
  int segments() const { return shape == kFigureEight ? 3 : 6; }
  float segment_end(int seg) const;  // s from the start
  uint64_t interval_us() const { return shape == kFigureEight ? 20000 : 100000; }
};
// The store's indexes of the mission's parameters: names resolved once, values read when they change.
class MissionParams {
 public:
  bool resolve(const core::Params& p);  // false if the store lacks any of them
  void read(const core::Params& p, Mission* m) const;

 private:
  static constexpr int kCount = 10;
  int index_[kCount] = {};
};
// False if the store lacks the mission's parameters.
bool mission_from_params(const core::Params& p, Mission* m);
// Setpoint at t (s since the start): position NED; velocity and acceleration feed-forward (NaN for the
// square). Returns the segment (square: 0 hold, 1..4 corners, 5 hold; figure-eight: 0 hold, 1 loops, 2 hold).
int mission_setpoint(const Mission& m, float t, float pos[3], float vel[3], float acc[3]);

class SetpointSquare final : public core::WorkItem {
 public:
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
  MissionParams params_;
  Mission mission_;
  uint32_t param_generation_ = 0;
  bool running_ = false, finished_ = false;
  uint64_t start_ = 0, next_publish_ = 0;
  core::IntervalGate status_gate_;
};

}  // namespace nnfc::setpoint_square
