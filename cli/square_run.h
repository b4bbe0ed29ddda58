// One square flight as `nnfc fly` sets it up: the SITL board for a robot (optionally a vehicle that
// differs from it, harsher sensors, wind, battery sag), the controller prepared on it, the robot's
// parameter file, the mission file and --param overrides applied. Shared by `nnfc fly` and
// `nnfc robustness`.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "data_files.h"
#include "sim/robot_config.h"
#include "sitl/controllers.h"
#include "sitl/sitl.h"

namespace nnfc::cli {

struct SquareRunSpec {
  std::string robot = data_file("configs/robots/x500.yaml");
  std::string controller = "classical";
  std::string policy;  // "" = the controller's default
  std::string params;  // "" = configs/params/<robot>.yaml
  std::string mission = data_file("configs/missions/square.yaml");
  std::vector<std::string> param_overrides;  // NAME=VALUE
  sitl::SitlOptions options;
};

// Timings a learned controller reports on neural_control (us per control step); none for the cascade.
struct ControllerTiming {
  uint32_t seen = 0;
  uint64_t steps = 0;
  double inference_sum = 0, step_sum = 0;
  int32_t inference_max = 0, step_max = 0;
  double inference_mean() const { return steps ? inference_sum / double(steps) : 0; }
  double step_mean() const { return steps ? step_sum / double(steps) : 0; }
};

struct SquareRun {
  sim::RobotConfig robot;
  std::unique_ptr<sitl::Sitl> sitl;
  sitl::PreparedController prepared;
  std::shared_ptr<ControllerTiming> timing;
};

// Throws std::runtime_error naming the option or file at fault.
SquareRun prepare_square_run(const SquareRunSpec& spec);

}  // namespace nnfc::cli
