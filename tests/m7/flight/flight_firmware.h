// The whole flight firmware of the Cortex-M7 image, board-agnostic: the same modules SITL runs
// (estimator, commander, mc_control, setpoint_square, neural_control with the compiled-in policy and
// its flight mode registered with the commander by name), the X500 airframe as constants, and the
// logger writing ULog to a RAM buffer.
//
// The replay feeds it a sensor sequence recorded from a SITL flight (../replay/sensor_sequence.h: the
// X500's IMU at 650 Hz, the external pose at 100 Hz, and the flight's commands: arm, take off, neural
// mode with the square mission, position mode), with the parameters that flight set. The same source
// is compiled for the host (to produce the expected motor commands) and for the M7 (to compare).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::m7_flight {

struct StepResult {
  bool motors_published = false;
  float motors[4] = {0, 0, 0, 0};
  uint8_t nav_state = 0;
  bool armed = false;
};

// Builds the firmware (once) and opens the sequence (kept by pointer). False with *why set when a
// module refuses to start, a recorded parameter is refused, or the sequence is malformed.
bool init(const uint8_t* sequence, size_t size, const char** why);
uint32_t num_steps();  // records in the sequence
// Replays the next record: the board's publishes at its time (or its command), then the work queue.
// False (with *why) when the record is malformed.
bool step(StepResult* r, const char** why);
// The flight modes' ids, the neural module's published steps, the log size, for the report.
int neural_mode_id();
uint32_t neural_steps();
size_t log_bytes();
uint32_t log_dropped();          // messages the full log buffer refused
const uint8_t* log_data();
// Command c as a fraction of the motor's maximum thrust, through the firmware's own thrust curve and
// THR_MDL_FAC (the value the recorded flight set).
float thrust_fraction(float c);

}  // namespace nnfc::m7_flight
