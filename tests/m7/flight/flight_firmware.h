// The whole flight firmware of the Cortex-M7 image, board-agnostic: the same modules SITL runs
// (estimator, commander, mc_control, setpoint_square, neural_control with its flight mode and the
// compiled-in policy), the X500 airframe as constants, and the logger writing ULog to a RAM buffer.
//
// The replay scenario feeds it a deterministic sensor sequence (IMU at 650 Hz, external pose at
// 100 Hz: a take-off to 1 m with small attitude oscillations and a slow drift) and the commands of a
// flight (arm, take off, neural mode, position mode). The same source is compiled for the host (to
// produce the expected motor commands) and for the M7 (to compare against them).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::m7_flight {

inline constexpr uint32_t kSteps = 3250;  // 5 s of IMU samples at 650 Hz

struct StepResult {
  bool motors_published = false;
  float motors[4] = {0, 0, 0, 0};
  uint8_t nav_state = 0;
  bool armed = false;
};

// Builds the firmware (once). False with *why set when a module refuses to start.
bool init(const char** why);
// Runs scenario step i (0 <= i < kSteps) in order: the board's publishes for that sample time, any
// command due, then the work queue.
StepResult step(uint32_t i);
// The flight modes' ids, the neural module's published steps, the log size, for the report.
int neural_mode_id();
uint32_t neural_steps();
size_t log_bytes();
uint32_t log_dropped();          // messages the full log buffer refused
const uint8_t* log_data();

}  // namespace nnfc::m7_flight
