#include "modules/neural_control/neural_mode.h"

namespace nnfc::neural_control {

commander::ModeFlags NeuralMode::flags() const {
  commander::ModeFlags f;
  f.control_position = f.control_velocity = f.control_attitude = f.control_rates = false;
  f.control_allocation = false;  // the neural module publishes actuator_motors
  f.external_setpoint = true;    // the mission's setpoints; without them the module holds its entry point
  f.allow_arming = false;
  f.needs_position = true;
  return f;
}

const char* NeuralMode::entry_check(const commander::ModeInputs& in) const {
  if (const char* why = module_.entry_check()) return why;
  if (!in.attitude_fresh) return "attitude missing or stale";
  if (!in.angular_velocity_fresh) return "angular velocity missing or stale";
  // Entered below the envelope's floor, the mode would fail over at once.
  if (in.local_position && in.home[2] - in.local_position->z < module_.min_height())
    return "below NN_MIN_HGT above the takeoff point";
  return nullptr;
}

void NeuralMode::on_enter(const commander::ModeInputs& in) { module_.on_mode_enter(in.home[2]); }

void NeuralMode::update(const commander::ModeInputs&, commander::ModeOutput& out) {
  if (module_.fault() != Fault::kNone) out.failsafe_reason = fault_reason(module_.fault());
}

}  // namespace nnfc::neural_control
