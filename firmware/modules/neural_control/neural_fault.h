// Why the neural module stopped flying: each fault goes on mode_status with its reason, and the
// commander fails over to position mode (logging the reason in vehicle_status.failsafe_reason).
#pragma once
#include <stdint.h>

namespace nnfc::neural_control {

enum class Fault : uint8_t {
  kNone = 0,
  kNoModel,               // no verified model loaded
  kStalePosition,         // vehicle_local_position older than 100 ms, never published, or invalid
  kStaleAttitude,         // vehicle_attitude older than 50 ms or never published
  kStaleAngularVelocity,  // vehicle_angular_velocity older than 10 ms
  kNonFiniteInput,        // NaN/inf in the observation
  kNonFiniteOutput,       // NaN/inf in the network's actions
  kInferenceOverBudget,   // invoke took longer than NN_INF_BUDGET_US
  kTiltLimit,             // tilt, now or predicted (envelope.h), beyond NN_MAX_TILT
  kPositionErrorLimit,    // the predicted stop point (envelope.h) farther than NN_MAX_POS_ERR from the setpoint
  kRateLimit,             // roll/pitch rate beyond NN_MAX_RATE
  kYawRateLimit,          // yaw rate beyond NN_MAX_YAW_RATE
  kSpeedLimit,            // speed beyond NN_MAX_SPEED
  kPredictedGround,       // the predicted stop point lower than NN_MIN_HGT above the takeoff point
  kThrustEnvelope,        // total thrust command outside NN_THR_MIN..NN_THR_MAX x hover for NN_THR_TIME
};

inline const char* fault_reason(Fault f) {
  switch (f) {
    case Fault::kNone:
      return "";
    case Fault::kNoModel:
      return "neural: no verified model";
    case Fault::kStalePosition:
      return "neural: local position stale";
    case Fault::kStaleAttitude:
      return "neural: attitude stale";
    case Fault::kStaleAngularVelocity:
      return "neural: angular velocity stale";
    case Fault::kNonFiniteInput:
      return "neural: non-finite observation";
    case Fault::kNonFiniteOutput:
      return "neural: non-finite network output";
    case Fault::kInferenceOverBudget:
      return "neural: inference over budget";
    case Fault::kTiltLimit:
      return "neural: predicted tilt beyond NN_MAX_TILT";
    case Fault::kPositionErrorLimit:
      return "neural: predicted stop beyond NN_MAX_POS_ERR";
    case Fault::kRateLimit:
      return "neural: roll/pitch rate beyond NN_MAX_RATE";
    case Fault::kYawRateLimit:
      return "neural: yaw rate beyond NN_MAX_YAW_RATE";
    case Fault::kSpeedLimit:
      return "neural: speed beyond NN_MAX_SPEED";
    case Fault::kPredictedGround:
      return "neural: predicted stop below NN_MIN_HGT";
    case Fault::kThrustEnvelope:
      return "neural: thrust outside NN_THR_MIN..MAX";
  }
  return "neural: unknown fault";
}

}  // namespace nnfc::neural_control
