// The logger module: writes the flight as a PX4 ULog onto a byte sink (a RAM buffer on the board, a file
// in SITL). At init: header, info (system, board, toolchain), the formats of the logged topics and every
// parameter. Then on each run: each logged topic published since the last run (at most at its rate),
// parameter changes, logged strings for what the commander did (mode switches, failsafes with their
// reason, arming, refused commands), and a sync message every second.
//
// It runs when the fastest control-loop topics are published (vehicle_angular_velocity, actuator_motors)
// and when the commander answers a command or changes its status (vehicle_command_ack, vehicle_status:
// two commands between two control steps publish the commander's outputs and the setpoint twice), and
// polls the others, so it sees every publication; a topic published twice between two runs would lose
// the earlier value (counted in lost()).
#pragma once
#include <stdint.h>

#include "core/context.h"
#include "modules/logger/ulog_writer.h"

namespace nnfc::logger {

struct LoggedTopic {
  const char* name;      // topic name in msg::Topics
  uint32_t interval_us;  // at most one message per interval; 0: every publish the logger sees
};

// What issue 6 asks for, each at the rate it is published (the external force estimate at 50 Hz of its
// gyro rate). One list for both sets below.
// clang-format off
#define NNFC_LOGGER_DEFAULT_TOPICS                                                                  \
  {"vehicle_local_position", 0}, {"vehicle_attitude", 0}, {"vehicle_angular_velocity", 0},         \
  {"trajectory_setpoint", 0}, {"actuator_motors", 0}, {"vehicle_status", 0}, {"neural_control", 0}, \
  {"vehicle_control_mode", 0}, {"vehicle_command_ack", 0}, {"hover_thrust_estimate", 0},            \
  {"external_force_estimate", 20000}
// clang-format on
inline constexpr LoggedTopic kDefaultTopics[] = {NNFC_LOGGER_DEFAULT_TOPICS};
// SITL logs (`nnfc fly --ulog`) add the raw IMU samples at the gyro rate: system identification (issue 15)
// needs them with the motor commands (the board's RAM log keeps the default set).
inline constexpr LoggedTopic kSitlTopics[] = {NNFC_LOGGER_DEFAULT_TOPICS, {"sensor_gyro", 0}, {"sensor_accel", 0}};
#undef NNFC_LOGGER_DEFAULT_TOPICS

class Logger final : public core::WorkItem {
 public:
  static constexpr int kMaxTopics = UlogWriter::kMaxSubscriptions;

  Logger(core::Context& ctx, ByteSink& sink, const char* board_name);
  // Writes the definitions and subscribes. `topics`: the table of topics to log (kept by pointer).
  // False if the sink refused the definitions or a topic name is unknown (see error()).
  bool init(const LoggedTopic* topics, int count);
  template <int N>
  bool init(const LoggedTopic (&topics)[N]) {
    return init(topics, N);
  }
  bool init() { return init(kDefaultTopics); }
  void run() override;

  // A message of the board's own (e.g. "policy loaded"), timestamped now.
  void log_string(LogLevel level, const char* text);

  const char* error() const { return error_; }
  uint32_t lost() const { return lost_; }  // publications never logged (published twice between runs)
  uint32_t dropped() const { return writer_.dropped_messages(); }  // sink full
  uint32_t logged() const { return logged_; }

 private:
  struct Slot {
    core::TopicBase* topic;
    uint32_t interval_us;
    uint32_t seen;  // generation last looked at
    uint64_t last_logged_us;
    bool ever_logged;
  };
  void write_parameter(int index);
  void commander_strings(uint64_t now);

  core::Context& ctx_;
  UlogWriter writer_;
  const char* board_;
  const char* error_ = nullptr;
  Slot slots_[kMaxTopics] = {};
  int slot_count_ = 0;
  bool started_ = false;
  uint32_t lost_ = 0;
  uint32_t logged_ = 0;
  uint32_t param_generation_ = 0;
  float param_values_[core::Params::kCapacity] = {};
  core::IntervalGate sync_gate_;

  // What the commander strings are derived from.
  core::Subscription<msg::vehicle_status_s> status_sub_;
  core::Subscription<msg::vehicle_command_ack_s> ack_sub_;
  msg::vehicle_status_s status_{};
  bool have_status_ = false;
};

}  // namespace nnfc::logger
