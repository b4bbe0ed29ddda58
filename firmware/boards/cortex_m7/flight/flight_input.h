// What the flight image runs on: its input source, linked into the image beside main.cpp. A board with
// sensor drivers would read them here; the replay test (tests/m7/flight) gives a recorded SITL flight
// and checks the outputs. Each function returns or reports through the board's console.
#pragma once

namespace nnfc::m7_flight::input {

// After the firmware started (flight_firmware.h: init()): opens the input. False with *why set if it
// cannot be used.
bool begin(const char** why);
// Feeds the next input into the firmware (set_time, publish_*, command, run_pending) and takes its
// outputs (read_outputs). False when the input has ended (or failed: end() says so).
bool next();
// The run's verdict, reported on the console: the image's exit status (0 for success).
int end();

}  // namespace nnfc::m7_flight::input
