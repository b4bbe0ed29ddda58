// What a PX4 log holds, in nnfc's units, whichever PX4 version wrote it: the motor commands normalized
// to [0, 1] (actuator_motors, or actuator_outputs in PWM normalized by the log's own PWM range
// parameters). Used by identification (sysid/) and the flight figure (plot/).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "ulog/ulog_reader.h"

namespace nnfc::ulog {

struct PwmRange {
  double min = 1000, max = 2000;  // us: command 0 and command 1
  std::string from;               // the parameters it came from, e.g. "PWM_MAIN_MIN3/PWM_MAIN_MAX3"
};
// The PWM range of output channel `channel` (0-based): PWM_MAIN_MIN<n>/MAX<n> where set (> 0), else
// PWM_MAIN_MIN/MAX, else PWM_MIN/PWM_MAX (older PX4), else 1000..2000.
PwmRange pwm_range(const Log& log, int channel);

struct MotorCommands {
  std::vector<double> t_s;                   // timestamps, s (as Topic::times_s)
  std::vector<std::vector<double>> command;  // [motor][sample], [0, 1]; 0 where the motor is off
  std::vector<std::vector<bool>> armed;      // [motor][sample]: false where off (NaN, or PWM below min)
  std::string from;  // e.g. "actuator_outputs[0] channels 1-4, PWM 1075..1950 (PWM_MIN/PWM_MAX)"
};
// `channels` (0-based): which slots are the motors; empty: the first `count`. Nothing if the log has
// neither topic (or they are empty). Throws if a channel is beyond the topic's slots.
std::optional<MotorCommands> motor_commands(const Log& log, int count, const std::vector<int>& channels = {});

}  // namespace nnfc::ulog
