// The flight image's input in the replay test: a sensor sequence recorded from a SITL flight
// (../replay/sensor_sequence.h: the X500's IMU at 650 Hz, the external pose at 100 Hz, and the flight's
// commands: arm, take off, neural mode with the square mission, position mode), with the parameters that
// flight set, fed record by record into the Cortex-M7 board's flight firmware
// (firmware/boards/cortex_m7/flight/flight_firmware.h). The same source is compiled for the host (to
// produce the expected motor commands) and for the M7 (to compare).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "flight/flight_firmware.h"

namespace nnfc::m7_flight {

using StepResult = Outputs;

// Builds the firmware (once) and opens the sequence (kept by pointer). False with *why set when a
// module refuses to start, a recorded parameter is refused, or the sequence is malformed.
bool init(const uint8_t* sequence, size_t size, const char** why);
uint32_t num_steps();  // records in the sequence
// Replays the next record: the board's publishes at its time (or its command), then the work queue.
// False (with *why) when the record is malformed.
bool step(StepResult* r, const char** why);

}  // namespace nnfc::m7_flight
