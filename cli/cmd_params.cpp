// `nnfc params`: the firmware's parameters (name, type, default, range, unit, description), and the
// values a robot's parameter file sets.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "json_out.h"
#include "data_files.h"
#include "sim/robot_config.h"
#include "sitl/controllers.h"
#include "sitl/param_file.h"
#include "sitl/sitl.h"

namespace nnfc::cli {
namespace {

struct ParamsArgs {
  std::string robot = data_file("configs/robots/x500.yaml");
  std::string params;
  bool json = false;
};

int run_params(const ParamsArgs& a) {
  const sim::RobotConfig robot = sim::load_robot_config(a.robot);
  sitl::Sitl sitl(robot);  // the board's own modules
  // Controllers add their modules (and so their parameters: the neural mode's NN_*) when prepared.
  std::vector<sitl::PreparedController> prepared;
  for (const auto& c : sitl::controller_registry()) {
    try {
      prepared.push_back(c.prepare(sitl, sitl::ControllerOptions{}));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "nnfc params: controller '%s' not prepared, its parameters are missing: %s\n",
                   c.name.c_str(), e.what());
    }
  }
  std::string file = a.params.empty() ? sitl::default_param_file(a.robot, robot.name) : a.params;
  if (!file.empty()) sitl::load_param_file(file, sitl.params(), &robot);
  const core::Params& p = sitl.params();
  Json list = Json::array();
  for (int i = 0; i < p.count(); ++i) {
    const auto& d = p.def(i);
    const bool is_int = d.type == core::ParamType::Int32;
    if (a.json) {
      auto value = [is_int](double v) { return is_int ? Json(static_cast<long long>(std::llround(v))) : json_num(v); };
      list.push_back({{"name", d.name},
                      {"type", is_int ? "int32" : "float"},
                      {"value", value(p.get(i))},
                      {"default", value(d.def)},
                      {"min", value(d.min)},
                      {"max", value(d.max)},
                      {"unit", d.unit},
                      {"description", d.description}});
    } else {
      std::printf("%-17s %-5s %10g%s [%g .. %g] %-8s %s\n", d.name, is_int ? "int32" : "float", p.get(i),
                  p.is_default(i) ? " " : "*", d.min, d.max, d.unit, d.description);
    }
  }
  if (a.json)
    std::printf("%s\n", list.dump(2).c_str());
  else
    std::printf("(%d parameters; * = not the default: set by the robot file %s%s%s)\n", p.count(), a.robot.c_str(),
                file.empty() ? "" : " or by ", file.c_str());
  return 0;
}

RegisterCommand reg{"params", "List the firmware parameters (as set for a robot)", [](CLI::App& sub) -> RunFn {
                      auto a = std::make_shared<ParamsArgs>();
                      sub.add_option("--robot", a->robot, "robot config")->capture_default_str();
                      sub.add_option("--params", a->params, "parameter file (default configs/params/<robot>.yaml)");
                      sub.add_flag("--json", a->json, "JSON output");
                      return [a]() { return run_params(*a); };
                    }};

}  // namespace
}  // namespace nnfc::cli
