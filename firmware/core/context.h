// What a module gets from its board: the topics, the parameter store, the clock, the work queue that
// runs it, and the airframe (the vehicle as the firmware believes it).
#pragma once
#include "core/airframe.h"
#include "core/clock.h"
#include "core/params.h"
#include "core/work_queue.h"
#include "msg/topics.h"

namespace nnfc::core {

struct Context {
  msg::Topics& topics;
  Params& params;
  const Clock& clock;
  WorkQueue& queue;
  const Airframe& airframe;
};

}  // namespace nnfc::core
