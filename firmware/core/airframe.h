// The vehicle as the firmware believes it: motor geometry and limits (as PX4's CA_ROTOR* parameters).
// The board fills it: SITL from the robot config (plain data, no simulator types), the microcontroller
// from constants. Control allocation builds its effectiveness matrix from it; the neural module maps
// newtons to normalized commands with max_thrust and THR_MDL_FAC.
#pragma once
#include <stdint.h>

namespace nnfc::core {

struct Airframe {
  static constexpr int kMaxMotors = 8;
  struct Motor {
    float position[3];  // m, body FRD, from the centre of mass
    float axis[3];      // unit thrust direction, body FRD ((0, 0, -1) for an upright rotor)
    // Reaction torque per newton of thrust, signed as PX4's CA_ROTORn_KM (positive: the rotor turns
    // counter-clockwise seen from above). Body torque of one motor: position x (T axis) - km T axis.
    float km;          // m
    float max_thrust;  // N at command 1
  };
  int num_motors = 0;
  Motor motors[kMaxMotors] = {};
  float mass = 0;         // kg
  float inertia[3] = {};  // kg m^2, principal (x, y, z)
};

}  // namespace nnfc::core
