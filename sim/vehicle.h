// One simulated vehicle (SITL, demos, tests): a BatchT of one, so it is bitwise the same as that
// vehicle inside any batch (same robot, options and stream).
#pragma once
#include "sim/batch.h"

namespace nnfc::sim {

template <typename T>
class VehicleT {
 public:
  using State = VehicleStateT<T>;
  using Vec3 = Eigen::Matrix<T, 3, 1>;

  VehicleT(const RobotConfig& robot, const SimOptions& options, uint64_t stream = 0)
      : batch_(robot, 1, options, 1, stream) {}

  const RobotConfig& robot() const { return batch_.robot(); }
  int motor_count() const { return batch_.motor_count(); }
  double dt() const { return batch_.options().dt; }
  double time() const { return static_cast<double>(batch_.step_count()) * batch_.options().dt; }

  State state() const { return batch_.state(0); }
  void set_state(const State& s) { batch_.set_state(0, s); }
  void reset(const State& s) { batch_.reset(0, s); }
  uint8_t flags() const { return batch_.flags(0); }
  bool on_ground() const { return batch_.on_ground(0); }
  bool crashed() const { return batch_.crashed(0); }
  Vec3 acceleration() const { return batch_.acceleration(0); }
  Vec3 specific_force_body() const { return batch_.specific_force_body(0); }

  void set_scales(const ParamScales& s) { batch_.set_scales(0, s); }
  void set_command(int motor, T c) { batch_.set_command(0, motor, c); }
  void set_commands(std::span<const T> c) { batch_.set_commands(c); }  // motor_count() values
  void set_thrust(int motor, T newtons) { batch_.set_thrust(0, motor, newtons); }
  void set_external_wrench(const Vec3& f_world, const Vec3& tau_body) {
    batch_.set_external_wrench(0, f_world, tau_body);
  }

  void step() { batch_.step(); }

 private:
  BatchT<T> batch_;
};

using Vehicle = VehicleT<float>;
using VehicleD = VehicleT<double>;

}  // namespace nnfc::sim
