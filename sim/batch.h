// N vehicles of one robot type stepped together. Storage is structure-of-arrays (one contiguous array
// per state component, padded to whole blocks of kBlock vehicles) so the step kernel vectorizes; blocks
// are split across threads. Every vehicle's result is bitwise the same whatever N, its index, or the
// number of threads (Vehicle, the single-vehicle class, runs the same kernel).
//
// Per step: motor commands (held until changed) -> commanded rotor speed through the thrust curve ->
// exact first-order lag over the step -> thrust k w^2 and reaction torques -> rigid-body RK4 (or
// semi-implicit Euler) with gravity, drag, external + random disturbance wrench -> ground contact.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sim/robot_config.h"
#include "sim/state.h"

namespace nnfc::sim {

template <typename T>
class BatchT {
 public:
  using State = VehicleStateT<T>;
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  static constexpr int kBlock = 16;  // vehicles per kernel block

  // Read access to one state component of all vehicles (pointer to size() contiguous values).
  enum class Field { kPx, kPy, kPz, kVx, kVy, kVz, kQw, kQx, kQy, kQz, kWx, kWy, kWz };

  // threads <= 0: one per hardware core. Vehicle i draws disturbances from stream first_stream + i.
  BatchT(const RobotConfig& robot, int n, const SimOptions& options, int threads = 1, uint64_t first_stream = 0);
  ~BatchT();
  BatchT(const BatchT&) = delete;
  BatchT& operator=(const BatchT&) = delete;

  int size() const { return n_; }
  int motor_count() const { return m_; }
  const RobotConfig& robot() const { return robot_; }
  const SimOptions& options() const { return options_; }
  int threads() const;

  // --- state
  State state(int i) const;
  void set_state(int i, const State& s);  // keeps flags, scales, commands and disturbance
  // set_state + clears contact flags and the disturbance process, rotor speeds as in s.
  void reset(int i, const State& s);
  const T* field(Field f) const;
  const T* rotor_speed(int motor) const;
  uint8_t flags(int i) const;  // ContactFlags
  bool on_ground(int i) const { return flags(i) & kOnGround; }
  bool crashed(int i) const { return flags(i) & kCrashed; }
  // Mean acceleration over the last step (world NED, m/s^2, includes contact forces, not gravity's
  // removal): the accelerometer's specific force is R^T (acceleration - g e_z).
  Vec3 acceleration(int i) const;
  Vec3 specific_force_body(int i) const;

  // --- domain randomization (applies from the next step; the nominal robot stays in robot())
  void set_scales(int i, const ParamScales& s);
  ParamScales scales(int i) const;
  void randomize_scales(const ScaleRanges& ranges, uint64_t seed);  // vehicle i <- sample_scales(ranges, seed, i)

  // --- inputs, held until changed
  void set_command(int i, int motor, T command);    // normalized, clamped to [0,1]
  void set_commands(std::span<const T> row_major);  // size() x motor_count(), vehicle-major
  // Newtons through the motor's nominal inverse thrust curve, clamped to [0, max_thrust] (as the
  // flight stack does: the vehicle's actual thrust differs when its thrust-coefficient scale != 1).
  void set_thrust(int i, int motor, T newtons);
  void set_thrusts(std::span<const T> row_major);
  T command(int i, int motor) const;
  // Extra wrench added to the random disturbance: force in world NED (N), torque in body FRD (N m).
  void set_external_wrench(int i, const Vec3& force_world, const Vec3& torque_body);
  // The random disturbance force's std (N per world axis) from the next step on, every vehicle; its
  // correlation time stays the robot's (a training curriculum ramps the gusts).
  void set_force_disturbance_std(double std);

  // --- stepping
  void step();                                        // all vehicles, one options().dt, on threads() threads
  void step_blocks(int first_block, int last_block);  // blocks [first, last) only: for a caller's own pool
  int block_count() const { return padded_ / kBlock; }
  uint64_t step_count() const { return steps_; }

 private:
  struct Impl;
  RobotConfig robot_;
  SimOptions options_;
  int n_, m_, km_ = 0, padded_;  // km_: motors the kernel steps (m_ padded to 4, 6 or 8)
  uint64_t steps_ = 0;
  std::unique_ptr<Impl> impl_;
};

// The step kernel variant this CPU runs ("avx512", "avx2" or "generic"; NNFC_SIM_KERNEL caps it).
const char* step_kernel_name();

using Batch = BatchT<float>;
using BatchD = BatchT<double>;

}  // namespace nnfc::sim
