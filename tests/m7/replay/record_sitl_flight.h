// Host side: flies the X500 in SITL (square mission in the neural mode, the compiled-in policy, seed 1,
// sensor noise on) and records what the SITL board published into the firmware, as a sensor sequence
// (sensor_sequence.h). Also returns the motor commands the SITL firmware published for each record, so
// that a replay can be checked against the flight itself.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace nnfc::m7_replay {

struct RecordedMotors {
  bool published = false;  // actuator_motors published while this record was processed
  std::array<float, 4> motors{};
};

struct Recording {
  std::vector<uint8_t> bytes;          // the .nnfcseq file
  std::vector<RecordedMotors> motors;  // per record
  uint32_t neural_steps = 0;           // motor commands the neural module published
  double flight_seconds = 0;
};

// source_dir: the repository (configs/robots/x500.yaml, configs/params/x500.yaml). Throws
// std::runtime_error naming the step that failed.
Recording record_sitl_flight(const std::string& source_dir);

}  // namespace nnfc::m7_replay
