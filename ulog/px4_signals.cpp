#include "ulog/px4_signals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace nnfc::ulog {
namespace {

std::optional<double> param(const Log& log, const std::string& name) {
  auto it = log.parameters().find(name);
  if (it == log.parameters().end()) return std::nullopt;
  return it->second.value();
}

std::string channel_list(const std::vector<int>& ch) {
  bool consecutive = true;
  for (size_t i = 1; i < ch.size(); ++i) consecutive &= ch[i] == ch[i - 1] + 1;
  if (consecutive && ch.size() > 1) return std::to_string(ch.front() + 1) + "-" + std::to_string(ch.back() + 1);
  std::string s;
  for (size_t i = 0; i < ch.size(); ++i) {
    if (i) s += ",";
    s += std::to_string(ch[i] + 1);
  }
  return s;
}

}  // namespace

PwmRange pwm_range(const Log& log, int channel) {
  PwmRange r;
  const std::string n = std::to_string(channel + 1);
  // PX4 >= 1.11 per-channel values; -1 (or 0) means "use the global one".
  const char* pairs[][2] = {{"PWM_MAIN_MIN", "PWM_MAIN_MAX"}, {"PWM_MIN", "PWM_MAX"}};
  auto lo = param(log, "PWM_MAIN_MIN" + n), hi = param(log, "PWM_MAIN_MAX" + n);
  bool have_lo = lo && *lo > 0, have_hi = hi && *hi > 0;
  std::string from_lo = have_lo ? "PWM_MAIN_MIN" + n : "", from_hi = have_hi ? "PWM_MAIN_MAX" + n : "";
  for (const auto& p : pairs) {
    if (!have_lo) {
      auto v = param(log, p[0]);
      if (v && *v > 0) lo = v, have_lo = true, from_lo = p[0];
    }
    if (!have_hi) {
      auto v = param(log, p[1]);
      if (v && *v > 0) hi = v, have_hi = true, from_hi = p[1];
    }
  }
  if (have_lo) r.min = *lo;
  if (have_hi) r.max = *hi;
  if (!(r.max > r.min)) {  // nonsense in the log: say so rather than divide by zero
    r.min = 1000, r.max = 2000;
    from_lo = from_hi = "";
  }
  r.from = (from_lo.empty() ? std::string("default 1000") : from_lo) + "/" +
           (from_hi.empty() ? std::string("default 2000") : from_hi);
  return r;
}

std::optional<MotorCommands> motor_commands(const Log& log, int count, const std::vector<int>& channels_in) {
  std::vector<int> ch = channels_in;
  if (ch.empty())
    for (int i = 0; i < count; ++i) ch.push_back(i);
  MotorCommands m;
  m.command.resize(ch.size());
  m.armed.resize(ch.size());
  if (const Topic* am = log.find("actuator_motors"); am != nullptr && !am->empty()) {
    m.t_s = am->times_s();
    for (size_t j = 0; j < ch.size(); ++j) {
      const std::string path = "control[" + std::to_string(ch[j]) + "]";
      if (!am->has(path)) throw std::runtime_error("actuator_motors has no slot " + std::to_string(ch[j] + 1));
      for (double v : am->series(path)) {
        const bool on = std::isfinite(v);  // NaN: PX4's "motor off"
        m.armed[j].push_back(on);
        m.command[j].push_back(on ? std::clamp(v, 0.0, 1.0) : 0.0);
      }
    }
    m.from = "actuator_motors slots " + channel_list(ch);
    return m;
  }
  const Topic* ao = log.find("actuator_outputs");
  if (ao == nullptr || ao->empty()) return std::nullopt;
  m.t_s = ao->times_s();
  std::vector<std::string> ranges;
  for (size_t j = 0; j < ch.size(); ++j) {
    const std::string path = "output[" + std::to_string(ch[j]) + "]";
    if (!ao->has(path)) throw std::runtime_error("actuator_outputs has no channel " + std::to_string(ch[j] + 1));
    const PwmRange r = pwm_range(log, ch[j]);
    char b[96];
    std::snprintf(b, sizeof b, "%.0f..%.0f (%s)", r.min, r.max, r.from.c_str());
    ranges.push_back(b);
    for (double v : ao->series(path)) {
      // Below the minimum is the disarmed or failsafe value: the motor is off.
      const bool on = std::isfinite(v) && v >= r.min - 1;
      m.armed[j].push_back(on);
      m.command[j].push_back(on ? std::clamp((v - r.min) / (r.max - r.min), 0.0, 1.0) : 0.0);
    }
  }
  bool same = true;
  for (const auto& r : ranges) same &= r == ranges.front();
  std::string rs = same ? ranges.front() : "";
  for (size_t j = 0; !same && j < ranges.size(); ++j) {
    if (j) rs += ", ";
    rs += ranges[j];
  }
  m.from = "actuator_outputs[0] channels " + channel_list(ch) + ", PWM " + rs;
  return m;
}

}  // namespace nnfc::ulog
