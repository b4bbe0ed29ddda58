#include "modules/commander/external_mode.h"

#include <stddef.h>

namespace nnfc::commander {

bool ExternalMode::init(const char* name, const ModeFlags& flags) {
  size_t i = 0;
  for (; name[i]; ++i) {
    if (i + 1 >= sizeof name_) return false;
    name_[i] = name[i];
  }
  name_[i] = '\0';
  flags_ = flags;
  has_status_ = false;
  return i > 0;
}

const char* ExternalMode::entry_check(const ModeInputs& in) const {
  if (!has_status_) return "the mode's module has not reported";
  if (!status_.ready) return status_.reason;
  if (!in.attitude_fresh) return "attitude missing or stale";
  if (!in.angular_velocity_fresh) return "angular velocity missing or stale";
  // Entered below the module's floor, the mode would fail over at once.
  if (in.local_position && in.home[2] - in.local_position->z < status_.min_height)
    return "below the mode's minimum height above the takeoff point";
  return nullptr;
}

void ExternalMode::update(const ModeInputs& in, ModeOutput& out) {
  if (has_status_ && status_.fault && status_.timestamp >= in.entered_at) out.failsafe_reason = status_.reason;
}

}  // namespace nnfc::commander
