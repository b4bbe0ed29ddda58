// `nnfc fly`: flies the paper's square in SITL (arm, take off to 1 m, the square in the controller's
// mode, land, disarm), prints the scores and writes a CSV of the flight.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "boards/sitl/controllers.h"
#include "boards/sitl/param_file.h"
#include "boards/sitl/square_flight.h"
#include "command.h"
#include "data_files.h"
#include "sim/robot_config.h"

namespace nnfc::cli {
namespace {

struct FlyArgs {
  std::string robot = data_file("configs/robots/x500.yaml");
  std::string controller = sitl::find_controller("neural") ? "neural" : "classical";  // the main job: neural
  std::string policy;
  std::string params;   // "" = configs/params/<robot>.yaml
  std::string mission = data_file("configs/missions/square.yaml");
  std::vector<std::string> param_overrides;
  std::string csv = "runs/fly.csv";
  bool json = false;
  uint64_t seed = 1;
  bool no_noise = false;
  float takeoff_alt = 1.f;
  // The flown vehicle relative to its config (the firmware does not know): sim-to-real gaps.
  double motor_tau_scale = 1, mass_scale = 1, thrust_scale = 1, inertia_scale = 1;
};

std::string json_array(const std::array<double, 5>& a) {
  std::string s = "[";
  for (size_t i = 0; i < a.size(); ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%.4f", i ? ", " : "", a[i]);
    s += b;
  }
  return s + "]";
}

// Timings a learned controller reports on neural_control (us per control step); none for the cascade.
struct ControllerTiming {
  uint32_t seen = 0;
  uint64_t steps = 0;
  double inference_sum = 0, step_sum = 0;
  int32_t inference_max = 0, step_max = 0;
  double inference_mean() const { return steps ? inference_sum / double(steps) : 0; }
  double step_mean() const { return steps ? step_sum / double(steps) : 0; }
};

int run_fly(const FlyArgs& a) {
  const sim::RobotConfig robot = sim::load_robot_config(a.robot);
  const sitl::Controller* controller = sitl::find_controller(a.controller);
  if (!controller) {
    std::string known;
    for (const auto& c : sitl::controller_registry()) known += " " + c.name;
    throw std::runtime_error("--controller: unknown controller '" + a.controller + "' (known:" + known + ")");
  }
  sitl::SitlOptions so;
  so.seed = a.seed;
  so.sensor_noise = !a.no_noise;
  so.vehicle_scales.motor_time_constant = a.motor_tau_scale;
  so.vehicle_scales.mass = a.mass_scale;
  so.vehicle_scales.thrust_coefficient = a.thrust_scale;
  so.vehicle_scales.inertia = Eigen::Vector3d::Constant(a.inertia_scale);
  sitl::Sitl sitl(robot, so);

  // The controller first: its module adds its own parameters, which the files and --param may then set.
  sitl::ControllerOptions co;
  co.policy = a.policy;
  sitl::PreparedController prepared = controller->prepare(sitl, co);

  std::string param_file = a.params.empty() ? sitl::default_param_file(a.robot, robot.name) : a.params;
  // The robot file gave the vehicle's parameters (Sitl); the parameter file may only tune.
  if (!param_file.empty()) sitl::load_param_file(param_file, sitl.params(), &robot);
  if (!a.mission.empty() && std::filesystem::exists(a.mission)) sitl::load_param_file(a.mission, sitl.params(), &robot);
  for (const auto& p : a.param_overrides) sitl::apply_param_override(p, sitl.params(), "--param");
  for (auto& addon : sitl::fly_addon_registry())
    if (addon.before_flight) addon.before_flight(sitl);

  auto timing = std::make_shared<ControllerTiming>();
  sitl.add_step_observer([timing, &topic = sitl.topics().neural_control](const sitl::Sitl&) {
    if (topic.generation() == timing->seen) return;
    timing->seen = topic.generation();
    const msg::neural_control_s& m = topic.latest();
    ++timing->steps;
    timing->inference_sum += m.inference_time;
    timing->step_sum += m.controller_time;
    timing->inference_max = std::max(timing->inference_max, m.inference_time);
    timing->step_max = std::max(timing->step_max, m.controller_time);
  });

  sitl::SquareFlightOptions fo;
  fo.flight_mode = prepared.flight_mode;
  fo.takeoff_altitude = a.takeoff_alt;
  sitl::SquareFlight flight = sitl::fly_square(sitl, fo);
  for (auto& addon : sitl::fly_addon_registry())
    if (addon.after_flight) addon.after_flight(sitl, flight);

  if (!a.csv.empty()) {
    auto dir = std::filesystem::path(a.csv).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    sitl::write_flight_csv(flight, a.csv);
  }
  const auto& s = flight.summary;
  if (a.json) {
    std::printf(
        "{\"robot\": \"%s\", \"controller\": \"%s\", \"completed\": %s, \"failure\": \"%s\", \"crashed\": %s, "
        "\"failsafes\": %d, \"rmse_m\": %.4f, \"max_error_m\": %.4f, \"reach_time_s\": %s, \"overshoot_m\": %s, "
        "\"max_overshoot_m\": %.4f, \"hover_error_m\": %.4f, \"flight_time_s\": %.2f, \"wall_time_s\": %.3f, "
        "\"realtime_factor\": %.1f, \"neural_steps\": %llu, \"inference_us_mean\": %.3f, \"inference_us_max\": %d, "
        "\"step_us_mean\": %.3f, \"step_us_max\": %d, \"csv\": \"%s\"}\n",
        robot.name.c_str(), a.controller.c_str(), s.completed ? "true" : "false", s.failure.c_str(),
        s.crashed ? "true" : "false", s.failsafes, s.rmse, s.max_error, json_array(s.reach_time).c_str(),
        json_array(s.overshoot).c_str(), s.max_overshoot, s.hover_error, s.flight_time, s.wall_time,
        s.realtime_factor, static_cast<unsigned long long>(timing->steps), timing->inference_mean(),
        timing->inference_max, timing->step_mean(), timing->step_max, a.csv.c_str());
  } else {
    std::printf("nnfc fly: %s, controller %s (mode %s)\n", robot.name.c_str(), a.controller.c_str(),
                prepared.flight_mode.c_str());
    if (!s.completed) std::printf("  FAILED: %s\n", s.failure.c_str());
    std::printf("  square: position RMSE %.3f m, max error %.3f m, max overshoot %.3f m\n", s.rmse, s.max_error,
                s.max_overshoot);
    const char* names[5] = {"corner 1", "corner 2", "corner 3", "corner 4", "start"};
    for (int i = 0; i < 5; ++i)
      std::printf("  %-8s reached within 10 cm after %s, overshoot %.3f m\n", names[i],
                  s.reach_time[i] < 0 ? "never" : (std::to_string(s.reach_time[i]).substr(0, 5) + " s").c_str(),
                  s.overshoot[i]);
    std::printf("  hover error %.3f m RMS, failsafes %d\n", s.hover_error, s.failsafes);
    if (timing->steps)
      std::printf("  neural steps %llu: inference %.2f us mean (max %d), whole step %.2f us mean (max %d), host CPU\n",
                  static_cast<unsigned long long>(timing->steps), timing->inference_mean(), timing->inference_max,
                  timing->step_mean(), timing->step_max);
    std::printf("  %.1f s flown in %.2f s wall (%.0fx real time)%s%s\n", s.flight_time, s.wall_time, s.realtime_factor,
                a.csv.empty() ? "" : ", CSV ", a.csv.c_str());
  }
  return s.completed ? 0 : 2;
}

RegisterCommand reg{"fly", "Fly the square mission in SITL (arm, take off, square, land) and score it",
                    [](CLI::App& sub) -> RunFn {
  auto a = std::make_shared<FlyArgs>();
  sub.add_option("--robot", a->robot, "robot config (configs/robots/*.yaml)")->capture_default_str();
  sub.add_option("--controller", a->controller, "controller flying the square (neural, classical)")->capture_default_str();
  sub.add_option("--policy", a->policy, "policy file for a learned controller (.tflite)");
  sub.add_option("--params", a->params, "firmware parameter file (default configs/params/<robot>.yaml)");
  sub.add_option("--mission", a->mission, "mission parameter file")->capture_default_str();
  sub.add_option("--param", a->param_overrides, "override a parameter: NAME=VALUE (repeatable)");
  sub.add_option("--csv", a->csv, "CSV of the flight (\"\" for none)")->capture_default_str();
  sub.add_flag("--json", a->json, "print the summary as JSON");
  sub.add_option("--seed", a->seed, "sensor noise / disturbance seed")->capture_default_str();
  sub.add_flag("--no-noise", a->no_noise, "ideal sensors (no noise, bias or latency)");
  sub.add_option("--takeoff-alt", a->takeoff_alt, "takeoff altitude, m")->capture_default_str();
  sub.add_option("--motor-tau-scale", a->motor_tau_scale, "flown vehicle: motor time constants x this")->capture_default_str();
  sub.add_option("--mass-scale", a->mass_scale, "flown vehicle: mass x this")->capture_default_str();
  sub.add_option("--thrust-scale", a->thrust_scale, "flown vehicle: thrust coefficient x this")->capture_default_str();
  sub.add_option("--inertia-scale", a->inertia_scale, "flown vehicle: inertia x this")->capture_default_str();
  for (auto& addon : sitl::fly_addon_registry())
    if (addon.add_options) addon.add_options(sub);
  return [a]() { return run_fly(*a); };
}};

}  // namespace
}  // namespace nnfc::cli
