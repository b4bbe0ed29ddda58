// Time as the firmware sees it: monotonic microseconds. SITL implements it with lockstep time that the
// simulator advances; the Cortex-M7 board with a hardware timer. Modules only read it.
#pragma once
#include <stdint.h>

namespace nnfc::core {

class Clock {
 public:
  virtual uint64_t now_us() const = 0;

 protected:
  ~Clock() = default;
};

// Time that only moves when told to: SITL lockstep and tests.
class ManualClock final : public Clock {
 public:
  uint64_t now_us() const override { return now_; }
  void set_us(uint64_t t) { now_ = t; }
  void advance_us(uint64_t dt) { now_ += dt; }

 private:
  uint64_t now_ = 0;
};

// Does `now` lie at least `interval` after the last accepted time? Runs a module's slower parts at a
// rate while it is triggered by a faster topic.
struct IntervalGate {
  uint64_t last_us = 0;
  bool started = false;
  bool due(uint64_t now_us, uint64_t interval_us) {
    if (started && now_us - last_us < interval_us) return false;
    // Keep the phase (no drift) unless we fell behind by a whole interval.
    last_us = (started && now_us - last_us < 2 * interval_us) ? last_us + interval_us : now_us;
    started = true;
    return true;
  }
  void reset() { started = false; }
};

}  // namespace nnfc::core
