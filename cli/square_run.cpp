#include "square_run.h"

#include "sim/config_file.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "sitl/param_file.h"

namespace nnfc::cli {

SquareRun prepare_square_run(const SquareRunSpec& spec) {
  SquareRun run;
  run.robot = sim::load_robot_config(spec.robot);
  const sitl::Controller* controller = sitl::find_controller(spec.controller);
  if (!controller) {
    std::string known;
    for (const auto& c : sitl::controller_registry()) known += " " + c.name;
    throw std::runtime_error("--controller: unknown controller '" + spec.controller + "' (known:" + known + ")");
  }
  run.sitl = std::make_unique<sitl::Sitl>(run.robot, spec.options);
  sitl::Sitl& sitl = *run.sitl;

  // The controller first: its module adds its own parameters, which the files and --param may then set.
  sitl::ControllerOptions co;
  co.policy = spec.policy;
  run.prepared = controller->prepare(sitl, co);

  const std::string param_file =
      spec.params.empty() ? sitl::default_param_file(spec.robot, run.robot.name) : spec.params;
  // The robot file gave the vehicle's parameters (Sitl); the parameter file may only tune.
  if (!param_file.empty()) sitl::load_param_file(param_file, sitl.params(), &run.robot);
  if (!spec.mission.empty()) {  // a mission named but missing or empty is an error, never silently the default
    sim::read_config_file(spec.mission, "mission");
    sitl::load_param_file(spec.mission, sitl.params(), &run.robot);
  }
  for (const auto& p : spec.param_overrides) sitl::apply_param_override(p, sitl.params(), "--param");

  run.timing = std::make_shared<ControllerTiming>();
  sitl.add_step_observer([timing = run.timing, &topic = sitl.topics().neural_control](const sitl::Sitl&) {
    if (topic.generation() == timing->seen) return;
    timing->seen = topic.generation();
    const msg::neural_control_s& m = topic.latest();
    ++timing->steps;
    timing->inference_sum += m.inference_time;
    timing->step_sum += m.controller_time;
    timing->inference_max = std::max(timing->inference_max, m.inference_time);
    timing->step_max = std::max(timing->step_max, m.controller_time);
  });
  return run;
}

}  // namespace nnfc::cli
