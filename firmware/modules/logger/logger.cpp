#include "modules/logger/logger.h"

#include <string.h>

#include "core/text_builder.h"

namespace nnfc::logger {

Logger::Logger(core::Context& ctx, ByteSink& sink, const char* board_name)
    : WorkItem(ctx.queue), ctx_(ctx), writer_(sink), board_(board_name) {}

bool Logger::init(const LoggedTopic* topics, int count) {
  if (started_) return true;
  if (count > kMaxTopics) {
    error_ = "logger: too many topics";
    return false;
  }
  slot_count_ = 0;
  for (int i = 0; i < count; ++i) {
    core::TopicBase* t = ctx_.topics.find(topics[i].name);
    if (t == nullptr) {
      error_ = "logger: unknown topic in the logged-topics table";
      return false;
    }
    slots_[slot_count_++] = {t, topics[i].interval_us, t->generation(), 0, false};
  }
  const uint64_t now = ctx_.clock.now_us();
  bool ok = writer_.header(now) == WriteStatus::Ok;
  ok = ok && writer_.info("sys_name", "nnfc") == WriteStatus::Ok;
  ok = ok && writer_.info("ver_hw", board_) == WriteStatus::Ok;
#if defined(__GNUC__) && !defined(__clang__)
  ok = ok && writer_.info("sys_toolchain", "GNU GCC") == WriteStatus::Ok;
#elif defined(__clang__)
  ok = ok && writer_.info("sys_toolchain", "Clang") == WriteStatus::Ok;
#endif
  ok = ok && writer_.info("sys_toolchain_ver", __VERSION__) == WriteStatus::Ok;
  ok = ok && writer_.info("ver_data_format", static_cast<uint32_t>(1)) == WriteStatus::Ok;
  for (int i = 0; ok && i < slot_count_; ++i) ok = writer_.format(slots_[i].topic->format()) == WriteStatus::Ok;
  for (int i = 0; ok && i < ctx_.params.count(); ++i) {
    write_parameter(i);
    param_values_[i] = ctx_.params.get(i);
  }
  param_generation_ = ctx_.params.generation();
  for (int i = 0; ok && i < slot_count_; ++i)
    ok = writer_.add_logged(slots_[i].topic->format(), static_cast<uint16_t>(i)) == WriteStatus::Ok;
  if (!ok) {
    error_ = "logger: the sink refused the log's definitions";
    return false;
  }
  status_sub_.subscribe(ctx_.topics.vehicle_status);
  ack_sub_.subscribe(ctx_.topics.vehicle_command_ack);
  // The control loop's outputs, and the answer to every command: a board may send two commands between
  // two control steps (the square flight arms and takes off, or switches mode and starts the mission, in
  // one SITL step), and each changes vehicle_status, vehicle_control_mode and the setpoint.
  if (!trigger_on(ctx_.topics.vehicle_angular_velocity) || !trigger_on(ctx_.topics.actuator_motors) ||
      !trigger_on(ctx_.topics.vehicle_command_ack) || !trigger_on(ctx_.topics.vehicle_status)) {
    error_ = "logger: no trigger slot left";
    return false;
  }
  started_ = true;
  return true;
}

void Logger::write_parameter(int index) {
  const core::ParamDef& d = ctx_.params.def(index);
  if (d.type == core::ParamType::Int32)
    writer_.parameter(d.name, ctx_.params.get_int(index));
  else
    writer_.parameter(d.name, ctx_.params.get(index));
}

void Logger::log_string(LogLevel level, const char* text) {
  if (started_) writer_.logged_string(level, ctx_.clock.now_us(), text);
}

void Logger::commander_strings(uint64_t now) {
  msg::vehicle_status_s s;
  if (status_sub_.update(s)) {
    if (!have_status_ || s.nav_state != status_.nav_state) {
      char text[160];
      core::TextBuilder t(text, sizeof text);
      t.put("[commander] mode: ").put(s.nav_state_name, sizeof(s.nav_state_name));
      if (s.failsafe) t.put(" (failsafe: ").put(s.failsafe_reason, sizeof(s.failsafe_reason)).put(")");
      writer_.logged_string(s.failsafe ? LogLevel::Warning : LogLevel::Info, now, text);
    }
    if (have_status_ && s.arming_state != status_.arming_state) {
      writer_.logged_string(
          LogLevel::Info, now,
          s.arming_state == msg::vehicle_status_s::kArmingStateArmed ? "[commander] armed" : "[commander] disarmed");
    }
    status_ = s;
    have_status_ = true;
  }
  msg::vehicle_command_ack_s a;
  if (ack_sub_.update(a) && a.result != msg::vehicle_command_ack_s::kAccepted) {
    char text[160];
    core::TextBuilder t(text, sizeof text);
    t.put("[commander] command ").put_uint(a.command).put(" refused: ").put(a.reason, sizeof(a.reason));
    writer_.logged_string(LogLevel::Warning, now, text);
  }
}

void Logger::run() {
  if (!started_) return;
  const uint64_t now = ctx_.clock.now_us();
  if (sync_gate_.due(now, 1000000)) writer_.sync();
  if (ctx_.params.generation() != param_generation_) {
    param_generation_ = ctx_.params.generation();
    for (int i = 0; i < ctx_.params.count(); ++i)
      if (ctx_.params.get(i) != param_values_[i]) {
        param_values_[i] = ctx_.params.get(i);
        write_parameter(i);
      }
  }
  for (int i = 0; i < slot_count_; ++i) {
    Slot& s = slots_[i];
    const uint32_t g = s.topic->generation();
    if (g == s.seen) continue;
    const uint32_t missed = g - s.seen - 1;  // published more than once since the last look
    s.seen = g;
    uint64_t stamp;
    memcpy(&stamp, s.topic->raw(), sizeof(stamp));
    if (s.interval_us != 0 && s.ever_logged && stamp - s.last_logged_us < s.interval_us) continue;  // rate limit
    lost_ += missed;
    if (writer_.data(static_cast<uint16_t>(i), s.topic->raw()) == WriteStatus::Ok) ++logged_;
    s.last_logged_us = stamp;
    s.ever_logged = true;
  }
  commander_strings(now);
}

}  // namespace nnfc::logger
