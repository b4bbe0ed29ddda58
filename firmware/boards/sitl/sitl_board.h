// The SITL board's freestanding part: the firmware's storage (topics, parameters, the clock the
// simulator sets, the work queue, the airframe) and the modules every SITL flight runs (estimator,
// commander, mc_control, setpoint_square). The host side (sitl/sitl.h) owns one per simulated vehicle
// and drives it in lockstep: it sets the clock, publishes the sensor topics, runs the queue.
#pragma once
#include "core/context.h"
#include "modules/commander/commander.h"
#include "modules/estimator/estimator.h"
#include "modules/mc_control/mc_control.h"
#include "modules/setpoint_square/setpoint_square.h"

namespace nnfc::boards {

// The board's storage alone, no modules: what each module's Context points to. Tests and benches that
// run one module (or none) on a clock they set build on it.
struct BareBoard {
  BareBoard() = default;
  explicit BareBoard(const core::Airframe& a) : airframe(a) {}
  BareBoard(const BareBoard&) = delete;
  BareBoard& operator=(const BareBoard&) = delete;

  msg::Topics topics;
  core::Params params;
  core::ManualClock clock;
  core::WorkQueue queue;
  core::Airframe airframe;
  core::Context ctx{topics, params, clock, queue, airframe};
};

struct SitlBoard : BareBoard {
  explicit SitlBoard(const core::Airframe& a) : BareBoard(a) {}

  enum class InitError { kNone, kEstimator, kCommander, kMcControl, kSetpointSquare };
  // Starts the modules in run order (estimator, commander, controller, mission); estimator_only: the
  // estimator alone (the caller drives the motors). The first module that refused, or kNone.
  InitError init(bool estimator_only) {
    if (!estimator.init()) return InitError::kEstimator;
    if (estimator_only) return InitError::kNone;
    if (!commander.init()) return InitError::kCommander;
    if (!mc_control.init()) return InitError::kMcControl;
    if (!square.init()) return InitError::kSetpointSquare;
    return InitError::kNone;
  }

  estimator::Estimator estimator{ctx};
  commander::Commander commander{ctx};
  mc_control::McControl mc_control{ctx};
  setpoint_square::SetpointSquare square{ctx};
};

}  // namespace nnfc::boards
