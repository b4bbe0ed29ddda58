// Control allocation: body torque (N m) and collective thrust (N, along -z body) -> motor thrusts (N)
// through the pseudo-inverse of the airframe's effectiveness matrix, with saturation handled so that
// roll and pitch come before yaw: (1) roll, pitch and thrust are mixed and shifted along the thrust
// direction to fit the motor limits, roll and pitch reduced only if that is not enough; (2) yaw is added
// and reduced until it fits. Then thrusts -> normalized commands through the thrust curve (THR_MDL_FAC,
// core/thrust_curve.h).
#pragma once
#include "core/airframe.h"
#include "core/math.h"

namespace nnfc::mc_control {

struct AllocationResult {
  float thrust[core::Airframe::kMaxMotors] = {};   // N per motor, within [0, max_thrust]
  float command[core::Airframe::kMaxMotors] = {};  // normalized [0, 1]
  core::Vec3 torque_achieved;                      // N m, B * thrust
  float thrust_achieved = 0;                       // N
  // Per axis: +1 the achieved torque fell short of a positive demand, -1 of a negative one, 0 met.
  // The rate loop stops integrating in that direction (anti-windup).
  int saturation[3] = {0, 0, 0};
};

class ControlAllocation {
 public:
  // False if the geometry cannot produce independent roll, pitch, yaw and thrust (singular matrix).
  bool configure(const core::Airframe& airframe);
  bool configured() const { return n_ > 0; }
  int motor_count() const { return n_; }

  AllocationResult allocate(const core::Vec3& torque, float collective_thrust, float thr_mdl_fac) const;

  // Effectiveness B (4 x n): rows torque x, y, z (N m per N) and thrust along -z (N per N).
  float effectiveness(int row, int motor) const { return b_[row][motor]; }
  // Pseudo-inverse B+ (n x 4).
  float mix(int motor, int col) const { return m_[motor][col]; }
  float max_total_thrust() const { return max_total_; }

 private:
  void desaturate(float* u, const float* direction, float lo_gain, float hi_gain) const;
  int n_ = 0;
  float b_[4][core::Airframe::kMaxMotors] = {};
  float m_[core::Airframe::kMaxMotors][4] = {};
  float max_[core::Airframe::kMaxMotors] = {};
  float max_total_ = 0;
};

}  // namespace nnfc::mc_control
