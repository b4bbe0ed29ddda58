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

#include "command.h"
#include "data_files.h"
#include "sim/robot_config.h"
#include "sitl/controllers.h"
#include "sitl/square_flight.h"
#include "square_run.h"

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
  double noise_scale = 1, latency_ms = -1, wind_std = -1, thrust_sag = 0;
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

// Figures that do not exist print as "n/a" (text) or null (JSON), never as 0.
std::string fmt4(double v) {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}
std::string json_num(double v) { return std::isfinite(v) ? fmt4(v) : "null"; }
std::string actuation_json(const metrics::ActuationQuality& q) {
  return "{\"hold_std\": " + json_num(q.hold_std) + ", \"hold_std_max\": " + json_num(q.hold_std_max) +
         ", \"mean_abs_change\": " + json_num(q.mean_abs_change) + ", \"smoothness\": " + json_num(q.smoothness) +
         ", \"rate_hz\": " + json_num(q.rate_hz) + ", \"samples\": " + std::to_string(q.samples) + "}";
}

std::string heading_json(const std::vector<double>& h) {
  std::string j = "[";
  for (size_t i = 0; i < h.size(); ++i) j += (i ? ", " : "") + json_num(h[i]);
  return j + "]";
}

int run_fly(const FlyArgs& a) {
  SquareRunSpec spec;
  spec.robot = a.robot;
  spec.controller = a.controller;
  spec.policy = a.policy;
  spec.params = a.params;
  spec.mission = a.mission;
  spec.param_overrides = a.param_overrides;
  sitl::SitlOptions& so = spec.options;
  so.seed = a.seed;
  so.sensor_noise = !a.no_noise;
  so.vehicle_scales.motor_time_constant = a.motor_tau_scale;
  so.vehicle_scales.mass = a.mass_scale;
  so.vehicle_scales.thrust_coefficient = a.thrust_scale;
  so.vehicle_scales.inertia = Eigen::Vector3d::Constant(a.inertia_scale);
  so.noise_scale = a.noise_scale;
  so.estimate_latency_ms = a.latency_ms;
  so.wind_force_std = a.wind_std;
  so.thrust_sag = a.thrust_sag;
  SquareRun run = prepare_square_run(spec);
  sitl::Sitl& sitl = *run.sitl;
  const sim::RobotConfig& robot = run.robot;
  const sitl::PreparedController& prepared = run.prepared;
  const auto& timing = run.timing;
  for (auto& addon : sitl::fly_addon_registry())
    if (addon.before_flight) addon.before_flight(sitl);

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
        "\"step_us_mean\": %.3f, \"step_us_max\": %d, \"actuation\": %s, \"heading_error_deg\": %s, \"csv\": \"%s\"}\n",
        robot.name.c_str(), a.controller.c_str(), s.completed ? "true" : "false", s.failure.c_str(),
        s.crashed ? "true" : "false", s.failsafes, s.rmse, s.max_error, json_array(s.reach_time).c_str(),
        json_array(s.overshoot).c_str(), s.max_overshoot, s.hover_error, s.flight_time, s.wall_time,
        s.realtime_factor, static_cast<unsigned long long>(timing->steps), timing->inference_mean(),
        timing->inference_max, timing->step_mean(), timing->step_max, actuation_json(s.actuation).c_str(), heading_json(s.heading_error_deg).c_str(), a.csv.c_str());
  } else {
    std::printf("nnfc fly: %s, controller %s (mode %s)\n", robot.name.c_str(), a.controller.c_str(),
                prepared.flight_mode.c_str());
    if (!s.completed) std::printf("  FAILED: %s\n", s.failure.c_str());
    std::printf("  %s: position RMSE %.3f m, max error %.3f m, max overshoot %.3f m\n", s.figure_eight ? "figure-eight" : "square", s.rmse, s.max_error,
                s.max_overshoot);
    const char* names[5] = {"corner 1", "corner 2", "corner 3", "corner 4", "start"};
    for (int i = 0; i < 5 && !s.figure_eight; ++i)
      std::printf("  %-8s reached within 10 cm after %s, overshoot %.3f m\n", names[i],
                  s.reach_time[i] < 0 ? "never" : (std::to_string(s.reach_time[i]).substr(0, 5) + " s").c_str(),
                  s.overshoot[i]);
    std::printf("  hover error %.3f m RMS, failsafes %d\n", s.hover_error, s.failsafes);
    std::string head;
    for (double h : s.heading_error_deg) head += " " + (std::isfinite(h) ? std::to_string(h).substr(0, 5) : std::string("n/a"));
    std::printf("  heading error to the setpoint yaw over the last 2 s of each segment, deg:%s\n", head.c_str());
    const auto& q = s.actuation;
    std::printf("  motor commands (%.0f Hz): std while holding %s (worst %s), mean |du| per step %s, smoothness Sm %s\n",
                q.rate_hz, fmt4(q.hold_std).c_str(), fmt4(q.hold_std_max).c_str(), fmt4(q.mean_abs_change).c_str(),
                fmt4(q.smoothness).c_str());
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
  sub.add_option("--takeoff-alt", a->takeoff_alt, "takeoff altitude, m")->capture_default_str()->check(CLI::PositiveNumber);
  sub.add_option("--motor-tau-scale", a->motor_tau_scale, "flown vehicle: motor time constants x this")->capture_default_str()->check(CLI::PositiveNumber);
  sub.add_option("--mass-scale", a->mass_scale, "flown vehicle: mass x this")->capture_default_str()->check(CLI::PositiveNumber);
  sub.add_option("--thrust-scale", a->thrust_scale, "flown vehicle: thrust coefficient x this")->capture_default_str()->check(CLI::PositiveNumber);
  sub.add_option("--inertia-scale", a->inertia_scale, "flown vehicle: inertia x this")->capture_default_str()->check(CLI::PositiveNumber);
  sub.add_option("--noise-scale", a->noise_scale, "sensor and estimate noise x this")->capture_default_str()->check(CLI::NonNegativeNumber);
  sub.add_option("--latency-ms", a->latency_ms, "estimate latency, ms (default: the robot config's)")->check(CLI::Range(0.0, 1000.0));
  sub.add_option("--wind-std", a->wind_std, "wind gusts: force std per axis, N (1 s correlation)")->check(CLI::Range(0.0, 100.0));
  sub.add_option("--thrust-sag", a->thrust_sag, "battery sag: thrust falls by this fraction over 40 s")->capture_default_str()->check(CLI::Range(0.0, 0.9));
  for (auto& addon : sitl::fly_addon_registry())
    if (addon.add_options) addon.add_options(sub);
  return [a]() { return run_fly(*a); };
}};

}  // namespace
}  // namespace nnfc::cli
