// The neural flight mode as the commander sees it: no classical loop runs (the neural module drives the
// motors), setpoints come from a mission module; entry needs a verified policy; any module fault is a
// failsafe back to position mode with the fault as the logged reason. Register it with
// Commander::register_mode() and hand the id to the module:
//   NeuralMode mode{neural};  neural.set_mode_id(commander.register_mode(mode));
#pragma once
#include "modules/commander/flight_mode.h"
#include "modules/neural_control/neural_control.h"

namespace nnfc::neural_control {

class NeuralMode final : public commander::FlightMode {
 public:
  explicit NeuralMode(NeuralControl& module) : module_(module) {}
  const char* name() const override { return "neural"; }
  commander::ModeFlags flags() const override;
  const char* entry_check(const commander::ModeInputs& in) const override;
  void on_enter(const commander::ModeInputs&) override;
  void update(const commander::ModeInputs&, commander::ModeOutput& out) override;

 private:
  NeuralControl& module_;
};

}  // namespace nnfc::neural_control
