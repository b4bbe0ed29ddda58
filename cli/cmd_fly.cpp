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
#include "json_out.h"
#include "output_files.h"
#include "square_run.h"
#ifdef NNFC_HAVE_HITL
#include "sitl/hitl.h"
#endif

namespace nnfc::cli {
namespace {

struct FlyArgs {
  std::string robot = data_file("configs/robots/x500.yaml");
  std::string controller = sitl::find_controller("neural") ? "neural" : "classical";  // the main job: neural
  std::string policy;
  std::string params;  // "" = configs/params/<robot>.yaml
  std::string mission = data_file("configs/missions/square.yaml");
  std::vector<std::string> param_overrides;
  std::string out = "runs/fly";  // -o: BASE.csv here, BASE.ulg and BASE.png (cmd_fly_ulog.cpp)
  std::string csv;               // --csv: BASE.csv unless given
  bool json = false;
  uint64_t seed = 1;
  bool no_noise = false;
  float takeoff_alt = 1.f;
  // The flown vehicle relative to its config (the firmware does not know): sim-to-real gaps.
  double motor_tau_scale = 1, mass_scale = 1, thrust_scale = 1, inertia_scale = 1;
  double noise_scale = 1, latency_s = -1, wind_std = -1, thrust_sag = 0;
  // The external estimate drops out (sitl::SitlOptions); 2 s by default: past 100 ms + COM_POS_FS_DELAY (1 s).
  double outage_at_s = -1, outage_s = 2;
  // --hitl: the Cortex-M7 flight image under QEMU flies (sitl/hitl.h); the SITL board runs beside it.
  bool hitl = false;
  std::string hitl_image = std::string(NNFC_SOURCE_DIR) + "/build/m7/firmware/boards/cortex_m7/nnfc_m7_hitl.elf";
  double hitl_timeout_s = 20;
};

#ifdef NNFC_HAVE_HITL
// The STM32H743 of the paper's Pixracer Pro, at 650 Hz, and the cycles per instruction the paper's TFLM
// figure implies (93.4 us at 460 MHz = 43k cycles for about 21k instructions).
constexpr double kH743Hz = 460e6, kGyroHz = 650, kCyclesPerInsn = 43.0 / 21.0;

Json hitl_json(const sitl::HitlReport& r) {
  auto count = [](const sitl::InsnCount& c) {
    Json j;
    j["n"] = c.n;
    j["mean"] = json_num(c.mean, 1);
    j["min"] = c.min;
    j["max"] = c.max;
    return j;
  };
  Json j, modules;
  j["exchanges"] = r.exchanges;
  j["control_steps"] = r.control_steps;
  j["insn_step"] = count(r.step);
  for (const auto& m : r.modules) modules[m.name] = count(m);
  j["insn_modules"] = modules;
  j["insn_per_gyro_period"] = json_num(r.insn_per_gyro_period, 1);
  j["cycles_per_insn_assumed"] = json_num(kCyclesPerInsn, 3);
  j["stm32h743_share_at_650hz"] = json_num(r.insn_per_gyro_period * kCyclesPerInsn * kGyroHz / kH743Hz, 4);
  j["max_thrust_diff_vs_sitl_board"] = json_num(r.max_thrust_diff, 9);
  j["compared_steps"] = r.compared;
  j["publish_mismatches"] = r.publish_mismatches;
  j["mode_mismatches"] = r.mode_mismatches;
  j["frames_dropped"] = r.frames_dropped;
  j["frames_corrupted"] = r.frames_corrupted;
  j["image_crc_errors"] = r.image_crc_errors;
  j["log_bytes"] = r.log_bytes;
  j["log_dropped"] = r.log_dropped;
  j["wall_time_s"] = json_num(r.wall_s, 2);
  j["policy_switch"] = r.policy_switch.empty() ? Json() : Json(r.policy_switch);  // --policy: what the image said
  j["policy_upload_wall_s"] = r.policy_switch.empty() ? Json() : json_num(r.policy_upload_wall_s, 2);
  j["insn_policy_switch"] = r.policy_switch.empty() ? Json() : Json(r.policy_switch_insn.max);
  return j;
}

void print_hitl(const sitl::HitlReport& r) {
  std::printf(
      "  hardware in the loop (QEMU mps2-an500, -icount shift=0; counts from the image's 25 MHz timer, "
      "40 instructions per tick):\n");
  if (!r.policy_switch.empty())
    std::printf(
        "    uploaded over MAVLink FTP in %.1f s wall; the image (%.0f instructions to verify and switch): %s\n",
        r.policy_upload_wall_s, r.policy_switch_insn.mean, r.policy_switch.c_str());
  std::printf("    %llu exchanges, %llu control steps; instructions per control step: min %llu, mean %.0f, max %llu\n",
              static_cast<unsigned long long>(r.exchanges), static_cast<unsigned long long>(r.control_steps),
              static_cast<unsigned long long>(r.step.min), r.step.mean, static_cast<unsigned long long>(r.step.max));
  for (const auto& m : r.modules)
    std::printf("    %-16s min %6llu  mean %8.1f  max %6llu\n", m.name.c_str(), static_cast<unsigned long long>(m.min),
                m.mean, static_cast<unsigned long long>(m.max));
  const double share = r.insn_per_gyro_period * kCyclesPerInsn * kGyroHz / kH743Hz;
  std::printf(
      "    %.0f instructions per gyro period: %.2f%% of a 460 MHz STM32H743 at 650 Hz, assuming %.2f cycles "
      "per instruction (the paper's TFLM: 43k cycles for ~21k instructions)\n",
      r.insn_per_gyro_period, 100 * share, kCyclesPerInsn);
  std::printf(
      "    motor commands vs the SITL board on the same inputs: max %.2e of max thrust over %llu steps "
      "(%llu publish and %llu mode mismatches)\n",
      r.max_thrust_diff, static_cast<unsigned long long>(r.compared),
      static_cast<unsigned long long>(r.publish_mismatches), static_cast<unsigned long long>(r.mode_mismatches));
  if (r.frames_dropped || r.frames_corrupted)
    std::printf("    link faults injected: %llu frames dropped, %llu corrupted (the image rejected %u)\n",
                static_cast<unsigned long long>(r.frames_dropped), static_cast<unsigned long long>(r.frames_corrupted),
                r.image_crc_errors);
  std::printf("    QEMU run %.2f s wall; the image's ULog %zu bytes (%llu messages refused by its full buffer)\n",
              r.wall_s, r.log_bytes, static_cast<unsigned long long>(r.log_dropped));
}
#endif

// A figure that does not exist prints "n/a" (text) or null (JSON), never 0.
std::string fmt4(double v) { return text_num(v, 4); }
// An unscored flight's actuation figures: none exist (null in JSON).
metrics::ActuationQuality unscored_actuation() {
  metrics::ActuationQuality q;
  q.hold_std = q.hold_std_max = q.mean_abs_change = q.smoothness = q.saturated_fraction = q.max_abs_change = q.rate_hz =
      NAN;
  return q;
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
  so.estimate_latency_ms = a.latency_s < 0 ? -1 : a.latency_s * 1000;  // --latency-s
  so.wind_force_std = a.wind_std;
  so.thrust_sag = a.thrust_sag;
  so.estimate_outage_at_s = a.outage_at_s;
  so.estimate_outage_s = a.outage_s;
  SquareRun run = prepare_square_run(spec);
  sitl::Sitl& sitl = *run.sitl;
#ifdef NNFC_HAVE_HITL
  std::unique_ptr<sitl::Hitl> hitl;
  sitl::HitlReport hitl_report;
  if (a.hitl) {
    if (!std::filesystem::is_regular_file(a.hitl_image))
      throw std::runtime_error("--hitl-image: " + a.hitl_image +
                               " not found (cmake --preset m7 && cmake --build --preset m7)");
    sitl::HitlOptions ho;
    ho.image = a.hitl_image;
    ho.reply_timeout_s = a.hitl_timeout_s;
    ho.policy = a.policy;  // uploaded over the link before the flight; the SITL board beside it flies the same file
    hitl = std::make_unique<sitl::Hitl>(sitl, ho);
  }
#else
  if (a.hitl)
    throw std::runtime_error("--hitl: this nnfc was built without the MAVLink HIL module (Node/node-mavlink)");
#endif
  const sim::RobotConfig& robot = run.robot;
  const sitl::PreparedController& prepared = run.prepared;
  const auto& timing = run.timing;
  for (auto& addon : sitl::fly_addon_registry())
    if (addon.before_flight) addon.before_flight(sitl);
#ifdef NNFC_HAVE_HITL
  if (hitl) hitl->start();
#endif

  sitl::SquareFlightOptions fo;
  fo.flight_mode = prepared.flight_mode;
  fo.takeoff_altitude = a.takeoff_alt;
  sitl::SquareFlight flight = sitl::fly_square(sitl, fo);
#ifdef NNFC_HAVE_HITL
  if (hitl) {
    hitl_report = hitl->finish();
    if (hitl_report.log_dropped)
      std::fprintf(stderr, "nnfc fly: the image's log buffer was full: %llu messages not logged\n",
                   static_cast<unsigned long long>(hitl_report.log_dropped));
  }
#endif
  for (auto& addon : sitl::fly_addon_registry())
    if (addon.after_flight) addon.after_flight(sitl, flight);

  if (!a.csv.empty()) {
    make_parent(a.csv);
    sitl::write_flight_csv(flight, a.csv);
  }
  const auto& s = flight.summary;
  // Figures of a flight that never reached the end of its mission do not exist (null, "n/a").
  const double NA = std::nan("");
  auto scored = [&s, NA](double v) { return s.scored ? v : NA; };
  const bool neural = timing->steps > 0;
  if (a.json) {
    Json reach = Json::array(), overshoot = Json::array(), heading = Json::array();
    for (double r : s.reach_time) reach.push_back(json_num(s.scored && r >= 0 ? r : NA, 4));
    for (double o : s.overshoot) overshoot.push_back(json_num(scored(o), 4));
    for (double h : s.heading_error_deg) heading.push_back(json_num(h, 4));
    Json j;
    j["robot"] = robot.name;
    j["controller"] = a.controller;
    j["completed"] = s.completed;
    j["failure"] = s.failure;
    j["crashed"] = s.crashed;
    j["failsafes"] = s.failsafes;
    j["failsafe_events"] = s.failsafe_events;
    j["rmse_m"] = json_num(scored(s.rmse), 4);
    j["max_error_m"] = json_num(scored(s.max_error), 4);
    j["reach_time_s"] = reach;
    j["overshoot_m"] = overshoot;
    j["max_overshoot_m"] = json_num(scored(s.max_overshoot), 4);
    j["hover_error_m"] = json_num(scored(s.hover_error), 4);
    j["flight_time_s"] = json_num(s.flight_time, 2);
    j["wall_time_s"] = json_num(s.wall_time, 3);
    j["realtime_factor"] = json_num(s.realtime_factor, 1);
    j["neural_steps"] = timing->steps;
    j["inference_us_mean"] = neural ? json_num(timing->inference_mean(), 3) : Json();
    j["inference_us_max"] = neural ? Json(timing->inference_max) : Json();
    j["step_us_mean"] = neural ? json_num(timing->step_mean(), 3) : Json();
    j["step_us_max"] = neural ? Json(timing->step_max) : Json();
    j["actuation"] = s.scored ? actuation_json(s.actuation, 4) : actuation_json(unscored_actuation(), 4);
    j["heading_error_deg"] = heading;
    j["hover_thrust_ratio"] = json_num(s.thrust_ratio, 4);
    j["hover_thrust_ratio_valid"] = s.thrust_ratio_valid;
    j["csv"] = a.csv;
#ifdef NNFC_HAVE_HITL
    if (hitl) j["hitl"] = hitl_json(hitl_report);
#endif
    print_json(j);
  } else {
    std::printf("nnfc fly: %s, controller %s (mode %s)\n", robot.name.c_str(), a.controller.c_str(),
                prepared.flight_mode.c_str());
    if (!s.completed) std::printf("  FAILED: %s\n", s.failure.c_str());
    std::printf("  %s: position RMSE %s m, max error %s m, max overshoot %s m\n",
                s.figure_eight ? "figure-eight" : "square", text_num(scored(s.rmse), 3).c_str(),
                text_num(scored(s.max_error), 3).c_str(), text_num(scored(s.max_overshoot), 3).c_str());
    const char* names[5] = {"corner 1", "corner 2", "corner 3", "corner 4", "start"};
    for (int i = 0; i < 5 && !s.figure_eight; ++i)
      std::printf("  %-8s reached within 10 cm after %s, overshoot %s m\n", names[i],
                  !s.scored             ? "n/a"
                  : s.reach_time[i] < 0 ? "never"
                                        : (std::to_string(s.reach_time[i]).substr(0, 5) + " s").c_str(),
                  text_num(scored(s.overshoot[i]), 3).c_str());
    std::printf("  hover error %s m RMS, failsafes %d\n", text_num(scored(s.hover_error), 3).c_str(), s.failsafes);
    for (const std::string& e : s.failsafe_events) std::printf("    failsafe at %s\n", e.c_str());
    std::string head;
    for (double h : s.heading_error_deg)
      head += " " + (std::isfinite(h) ? std::to_string(h).substr(0, 5) : std::string("n/a"));
    std::printf("  heading error to the setpoint yaw over the last 2 s of each segment, deg:%s\n", head.c_str());
    if (std::isfinite(s.thrust_ratio))
      std::printf("  hover thrust estimate at the mission's end: %.3f of the airframe model's thrust per command%s\n",
                  s.thrust_ratio, s.thrust_ratio_valid ? "" : " (not valid: HTE_TAU 0, or not long enough in the air)");
    const auto& q = s.actuation;
    std::printf("  motor commands (%s Hz): std while holding %s (worst %s), mean |du| per step %s, smoothness Sm %s\n",
                text_num(scored(q.rate_hz), 0).c_str(), fmt4(scored(q.hold_std)).c_str(),
                fmt4(scored(q.hold_std_max)).c_str(), fmt4(scored(q.mean_abs_change)).c_str(),
                fmt4(scored(q.smoothness)).c_str());
    std::printf(
        "  motor saturation: %s%% of control steps with a motor below %.2f or above %.2f, max one-step change %s\n",
        text_num(100 * scored(q.saturated_fraction), 2).c_str(), metrics::kCommandFloor, metrics::kCommandCeiling,
        fmt4(scored(q.max_abs_change)).c_str());
    if (timing->steps)
      std::printf("  neural steps %llu: inference %.2f us mean (max %d), whole step %.2f us mean (max %d), host CPU\n",
                  static_cast<unsigned long long>(timing->steps), timing->inference_mean(), timing->inference_max,
                  timing->step_mean(), timing->step_max);
    std::printf("  %.1f s flown in %.2f s wall (%.0fx real time)%s%s\n", s.flight_time, s.wall_time, s.realtime_factor,
                a.csv.empty() ? "" : ", CSV ", a.csv.c_str());
#ifdef NNFC_HAVE_HITL
    if (hitl) print_hitl(hitl_report);
#endif
  }
  // Exit status: 0 the controller flew the mission; 2 the flight failed (arming or takeoff refused or not
  // reached, the mission not finished, a crash, no landing); 3 it landed but a failsafe took over from the
  // controller under test (e.g. an untrained policy tilting past NN_MAX_TILT). Errors in the input: 1.
  if (!s.completed) {
    std::fprintf(stderr, "nnfc fly: the flight failed: %s\n", s.failure.c_str());
    return 2;
  }
  if (s.failsafes > 0) {
    std::fprintf(stderr, "nnfc fly: %d failsafe(s): controller '%s' did not fly the mission itself\n", s.failsafes,
                 a.controller.c_str());
    return 3;
  }
  return 0;
}

RegisterCommand reg{
    "fly", "Fly the square mission in SITL (arm, take off, square, land) and score it", [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<FlyArgs>();
      sub.add_option("--robot", a->robot, "robot config (configs/robots/*.yaml)")->capture_default_str();
      sub.add_option("--controller", a->controller, "controller flying the square (neural, classical)")
          ->capture_default_str();
      sub.add_option("--policy", a->policy, "policy file for a learned controller (.tflite)");
      sub.add_option("--params", a->params, "firmware parameter file (default configs/params/<robot>.yaml)");
      sub.add_option("--mission", a->mission, "mission parameter file")->capture_default_str();
      sub.add_option("--param", a->param_overrides, "override a parameter: NAME=VALUE (repeatable)");
      sub.add_option("-o,--out", a->out,
                     "base of the output files: BASE.csv, BASE.ulg, BASE.png (each one overridden by "
                     "--csv, --ulog, --figure; \"\" for none)")
          ->capture_default_str();
      CLI::Option* csv = sub.add_option("--csv", a->csv, "CSV of the flight (default BASE.csv; \"\" for none)");
      sub.add_flag("--json", a->json, "print the summary as JSON");
      sub.add_option("--seed", a->seed, "sensor noise / disturbance seed")->capture_default_str();
      sub.add_flag("--no-noise", a->no_noise, "ideal sensors (no noise, bias or latency)");
      sub.add_option("--takeoff-alt", a->takeoff_alt, "takeoff altitude, m")
          ->capture_default_str()
          ->check(positive_number());
      sub.add_option("--motor-tau-scale", a->motor_tau_scale, "flown vehicle: motor time constants x this")
          ->capture_default_str()
          ->check(positive_number());
      sub.add_option("--mass-scale", a->mass_scale, "flown vehicle: mass x this")
          ->capture_default_str()
          ->check(positive_number());
      sub.add_option("--thrust-scale", a->thrust_scale, "flown vehicle: thrust coefficient x this")
          ->capture_default_str()
          ->check(positive_number());
      sub.add_option("--inertia-scale", a->inertia_scale, "flown vehicle: inertia x this")
          ->capture_default_str()
          ->check(positive_number());
      sub.add_option("--noise-scale", a->noise_scale, "sensor and estimate noise x this")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--latency-s", a->latency_s, "estimate latency, s (default: the robot config's)")
          ->check(CLI::Range(0.0, 1.0));
      sub.add_option("--wind-std", a->wind_std, "wind gusts: force std per axis, N (1 s correlation)")
          ->check(CLI::Range(0.0, 100.0));
      sub.add_option("--thrust-sag", a->thrust_sag, "battery sag: thrust falls by this fraction over 40 s")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 0.9));
      sub.add_option("--estimate-outage-at", a->outage_at_s,
                     "the position estimate drops out at this flight time, s "
                     "(the failsafe without position: descend)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--estimate-outage-s", a->outage_s, "how long the estimate stays out, s")
          ->capture_default_str()
          ->check(positive_number());
      sub.add_flag("--hitl", a->hitl,
                   "hardware in the loop: the Cortex-M7 flight image under QEMU flies, over its "
                   "emulated UART (MAVLink HIL messages, lockstep); needs the m7 build");
      sub.add_option("--hitl-image", a->hitl_image, "the HITL image (nnfc_m7_hitl.elf)")->capture_default_str();
      sub.add_option("--hitl-timeout-s", a->hitl_timeout_s, "wall seconds the image may take to answer")
          ->capture_default_str()
          ->check(positive_number());
      for (auto& addon : sitl::fly_addon_registry())
        if (addon.add_options) addon.add_options(sub);
      return [a, csv]() {
        if (!csv->count()) a->csv = a->out.empty() ? "" : a->out + ".csv";
        return run_fly(*a);
      };
    }};

}  // namespace
}  // namespace nnfc::cli
