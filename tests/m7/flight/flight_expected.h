// What the host build of the flight firmware published at each replay step (generated at build time).
#pragma once
#include "flight_replay.h"

namespace nnfc::m7_flight {

struct ExpectedStep {
  int motors_published;
  unsigned nav_state;
  int armed;
  float motors[4];
};
extern const ExpectedStep kExpected[];
extern const unsigned kExpectedSteps;  // records of the sequence the host replayed
extern const unsigned kExpectedNeuralSteps;

}  // namespace nnfc::m7_flight
