// Data the step kernel works on: constants of one robot type, pointers into a block of SoA storage.
#pragma once
// No Eigen here: the kernel translation units are built with ISA flags Eigen does not accept alone.

namespace nnfc::sim::detail {

inline constexpr int kMaxMotors = 8;  // = nnfc::sim::kMaxMotors (checked in batch.cpp)

inline constexpr int kStateSize = 13;  // px py pz vx vy vz qw qx qy qz wx wy wz

// Constants of one robot type and the step, shared by all vehicles of a batch.
template <typename T>
struct KernelConstants {
  T force_coef[kMaxMotors][3];   // body force per newton of motor thrust (the thrust axis)
  T torque_coef[kMaxMotors][3];  // body torque per newton: r x axis - direction * c_q * axis
  T drag_linear[3], drag_quadratic[3], drag_angular[3];
  T gravity, dt;
  T ground_z;
  bool ground;
  T crash_speed_sq, cos_crash_tilt;
};

// Pointers into the SoA storage at the first vehicle of a block (each array has >= kBlock values).
template <typename T>
struct KernelLanes {
  T* state[kStateSize];
  T* rotor[kMaxMotors];
  const T* rotor_cmd[kMaxMotors];    // commanded rotor speed, rad/s
  const T* k_thrust[kMaxMotors];     // N/(rad/s)^2, scaled
  const T* lag_up_half[kMaxMotors];  // 1 - exp(-dt / (2 tau_up)), scaled
  const T* lag_up_full[kMaxMotors];  // 1 - exp(-dt / tau_up)
  const T* lag_down_half[kMaxMotors];
  const T* lag_down_full[kMaxMotors];
  const T* inv_mass;
  const T* inertia[6];      // xx yy zz xy xz yz
  const T* inv_inertia[6];  // same order
  const T* force_ext[3];    // world N (user + disturbance)
  const T* torque_ext[3];   // body N m
  T* accel[3];              // mean acceleration over the step, world
  T* on_ground;             // 0 / 1
  T* touchdown;             // 0 / 1
  T* crashed;               // 0 / 1
};

}  // namespace nnfc::sim::detail
