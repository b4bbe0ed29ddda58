// Simulator state, options and per-vehicle parameter scales. World NED, body FRD, quaternion
// (w, x, y, z) Hamilton rotating body vectors into world (CONVENTIONS.md).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "sim/robot_config.h"

namespace nnfc::sim {

inline constexpr double kStandardGravity = 9.80665;

enum class Integrator { kRk4, kSemiImplicitEuler };

struct SimOptions {
  double dt = 0.001;  // fixed step, s
  Integrator integrator = Integrator::kRk4;
  double gravity = kStandardGravity;  // m/s^2 along world +z (down)
  bool ground = true;                 // ground plane at z = ground_z (NED: z > ground_z is below ground)
  double ground_z = 0;
  bool disturbances = true;  // apply robot.disturbance (nothing happens when its stds are 0)
  uint64_t seed = 1;         // disturbance random streams (vehicle i uses stream first_stream + i)
};

template <typename T>
struct VehicleStateT {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  Vec3 position = Vec3::Zero();                                      // world NED, m
  Vec3 velocity = Vec3::Zero();                                      // world NED, m/s
  Eigen::Quaternion<T> attitude = Eigen::Quaternion<T>::Identity();  // body FRD -> world NED
  Vec3 angular_velocity = Vec3::Zero();                              // body FRD, rad/s
  std::array<T, kMaxMotors> rotor_speed{};                           // rad/s, first motor_count() used
};

// Multiplicative scales of the nominal robot parameters for one vehicle (domain randomization).
struct ParamScales {
  double mass = 1;
  Eigen::Vector3d inertia{1, 1, 1};  // scales I_ij by sqrt(s_i s_j): stays positive definite
  double thrust_coefficient = 1;     // actual k (and max thrust); commands still use the nominal curve
  double motor_time_constant = 1;    // both up and down
};

// Uniform ranges [1 - x, 1 + x] for each scale (x in [0, 1)).
struct ScaleRanges {
  double mass = 0;
  double inertia = 0;  // drawn independently per axis
  double thrust_coefficient = 0;
  double motor_time_constant = 0;
};
// The scales of vehicle `index` for `seed` (same answer whatever the batch size or thread count).
ParamScales sample_scales(const ScaleRanges& ranges, uint64_t seed, uint64_t index);

// Ground contact flags.
enum ContactFlags : uint8_t {
  kOnGround = 1,   // resting on (or pushed into) the ground this step
  kTouchdown = 2,  // went from airborne to ground contact during the last step
  kCrashed = 4,    // touched down faster than crash_speed or tilted beyond crash_tilt (sticky until reset)
};

}  // namespace nnfc::sim
