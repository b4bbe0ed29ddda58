// A flight mode that another module flies (the neural mode), as the commander holds it: registered by
// name (Commander::register_external_mode), it knows its module only through the module's mode_status
// messages (readiness, height floor, faults), so the commander never calls into the module; the module
// acts while vehicle_control_mode carries the mode's id.
#pragma once
#include "modules/commander/flight_mode.h"
#include "msg/mode_status.h"

namespace nnfc::commander {

class ExternalMode final : public FlightMode {
 public:
  // False if the name is empty or longer than 15 characters.
  bool init(const char* name, const ModeFlags& flags);
  const char* name() const override { return name_; }
  ModeFlags flags() const override { return flags_; }
  // The module's readiness first, then the inputs a module flying the vehicle needs (fresh attitude and
  // rates), then its height floor above the takeoff point.
  const char* entry_check(const ModeInputs& in) const override;
  // A fault the module reported since the mode was entered: failsafe with the module's reason. (A
  // fault from an earlier visit stays in the last status until the module flies again; it is ignored.)
  void update(const ModeInputs& in, ModeOutput& out) override;
  void set_status(const msg::mode_status_s& s) {
    status_ = s;
    has_status_ = true;
  }

 private:
  char name_[16] = "";
  ModeFlags flags_;
  msg::mode_status_s status_{};
  bool has_status_ = false;
};

}  // namespace nnfc::commander
