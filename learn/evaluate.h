// Flies a policy over seeded start states in the simulator (no noise, nominal parameters) and scores
// it: reached the target (within tolerance, for good) by reach_s, hover error, time to reach.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "learn/dense_net.h"
#include "learn/task_config.h"
#include "sim/robot_config.h"

namespace nnfc::learn {

// obs: 15 x n column-major; actions: 4 x n.
using BatchPolicy = std::function<void(const float* obs, int n, float* actions)>;
BatchPolicy dense_policy(const DenseNet& net);

struct EvalOptions {
  double rate_hz = 100;     // policy rate
  int substeps = 2;         // physics steps per policy step
  int starts = 100;
  double distance = 1.0;    // start this far from the target, random direction
  double reach_s = 2.0;
  double tolerance = 0.05;  // m
  double duration_s = 5.0;
  std::uint64_t seed = 1000;
};
EvalOptions eval_options(const TaskConfig& task);

struct EvalResult {
  int starts = 0, successes = 0, crashes = 0;
  double success_rate = 0;
  double hover_error_mean = 0;   // mean distance over the last second, averaged over starts (m)
  double hover_error_max = 0;    // worst start's mean distance over the last second
  double time_to_reach_mean = 0; // over successful starts (s)
  double time_to_reach_max = 0;
  std::vector<double> time_to_reach; // per start; negative: never settled within tolerance
  std::string to_json() const;
};

EvalResult evaluate_position(const sim::RobotConfig& robot, const TaskConfig& task, const BatchPolicy& policy,
                             const EvalOptions& opt);

}  // namespace nnfc::learn
