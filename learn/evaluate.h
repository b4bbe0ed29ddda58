// Flies a policy over seeded start states and scores it: reached the target (within tolerance, for good)
// by reach_s, hover error, time to reach, and how smoothly it drives the motors.
// Deployed (the default): each start is flown as the firmware flies it, on the SITL board's IMU, estimate
// and estimator models (noise, biases, latency) with the policy run on every gyro sample, the neural
// module's held heading (from the start's toward the target's at NN_YAW_SLEW, the observation in its
// frame) and its safety envelope (a start it fails over counts as failed; a start it refuses as it
// stands, with a hover command, is drawn again); starts cover the missions (task eval.position per
// axis, eval.speed, init tilt and heading). Ideal: the policy at
// rate_hz on the true state, starts exactly `distance` away (the training task's view).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/params.h"
#include "learn/dense_net.h"
#include "learn/task_config.h"
#include "metrics/actuation.h"
#include "sim/robot_config.h"

namespace nnfc::learn {

// obs: 15 x n column-major; actions: 4 x n.
using BatchPolicy = std::function<void(const float* obs, int n, float* actions)>;
BatchPolicy dense_policy(const DenseNet& net);

struct EvalOptions {
  bool deployed = true;  // SITL's sensors, estimator and control rate (else: ideal)
  // Deployed: the neural module's safety envelope (firmware/modules/neural_control/envelope.h, the
  // firmware's own code with the NN_* defaults) judges every control step as the module does; a start
  // whose envelope faults fails (on the vehicle the neural mode fails over to position mode there).
  bool envelope = true;
  const core::Params* envelope_params = nullptr;  // the NN_* limits (neural_control_params.h); nullptr: defaults
  // Deployed: the board estimator's hover thrust estimate scales the policy's newtons, as in the neural
  // module (false: HTE_TAU 0, the commands are the policy's newtons through the curve alone).
  bool hover_thrust_estimate = true;
  // deployed: the neural module's lean into the board estimator's external force estimate (NN_EXTF_K,
  // the task's extf_k, which training writes into the policy); 0: none.
  double extf_k = 0;
  double extf_tilt = 0;  // deployed: the module's tilt into that estimate (NN_EXTF_TILT, the task's extf_tilt)
  // false: the CAPS spectral smoothness is not computed (NaN): most of an eval's cost, and no part of the
  // quality bar (training's periodic evals; the final one computes it).
  bool spectral_smoothness = true;
  double position = 2.0;  // deployed: start position error up to this per axis, m
  double speed = 1.0;     // deployed: start speed up to this, m/s
  double hold_s = 2.0;    // actuation-quality hold window at the end of each start
  int threads = 0;        // deployed: vehicles stepped in parallel (0: all cores); the policy runs batched
  double rate_hz = 100;   // ideal: policy rate
  int substeps = 2;       // physics steps per policy step
  int starts = 100;
  double distance = 1.0;  // start this far from the target, random direction
  double reach_s = 2.0;
  double tolerance = 0.05;  // m
  double duration_s = 5.0;
  std::uint64_t seed = 1000;
  int trace_start = -1;        // >= 0: record this start's trajectory in EvalResult::trace
  int observations_every = 0;  // deployed: > 0 keeps every Nth observation of every start (calibration sets)
};
EvalOptions eval_options(const TaskConfig& task);

struct EvalResult {
  int starts = 0, successes = 0, crashes = 0;
  int envelope_trips = 0;  // deployed: starts the envelope failed over (not successes, even if they arrive)
  int starts_redrawn = 0;  // deployed: drawn again because the envelope refuses the start state at entry
  double success_rate = 0;
  double hover_error_mean = 0;    // mean distance over the last second, averaged over starts that did not crash (m)
  double hover_error_max = 0;     // worst such start's mean distance over the last second
  double time_to_reach_mean = 0;  // over successful starts (s)
  double time_to_reach_max = 0;
  std::vector<double> time_to_reach;  // per start; negative: never settled within tolerance
  double control_rate_hz = 0;
  // Actuation quality averaged over starts that did not crash (hold window: the last hold_s seconds).
  metrics::ActuationQuality actuation;
  // Per start: what it started from and how it ended (for finding which starts fail).
  struct Start {
    float distance = 0, tilt_deg = 0, yaw_error_deg = 0, speed = 0,
          closing_speed = 0;  // closing: velocity toward the target
    double hover_error = 0, min_distance_after_reach_s = 0;
    float max_tilt_deg = 0;  // over the flight (the firmware's neural mode fails over past NN_MAX_TILT)
    bool crashed = false;
    // The envelope's first fault (neural_control::Fault as its integer; 0: none) and when, s from the
    // start. The start flies on with the policy after it, so its other figures still describe the policy.
    int envelope_fault = 0;
    double envelope_fault_s = -1;
    int envelope_fault_step = -1;  // the control step (0: the first, where the start state itself is judged)
    metrics::ActuationQuality actuation;
  };
  std::vector<Start> per_start;
  // One row per policy step of EvalOptions::trace_start: time, the 15 observations, the 4 actions.
  std::vector<std::array<float, 20>> trace;
  std::vector<std::array<float, 15>> observations;  // EvalOptions::observations_every
};

EvalResult evaluate_position(const sim::RobotConfig& robot, const TaskConfig& task, const BatchPolicy& policy,
                             const EvalOptions& opt);

// The quality bar of `nnfc train` and the shipped policies: success (deployed: no envelope fault) >= 95%
// and hold std <= the task's.
bool meets_quality_bar(const EvalResult& r, const TaskConfig& task);

}  // namespace nnfc::learn
