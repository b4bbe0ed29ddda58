// `nnfc eval`: flies a policy (--policy: a .tflite through the firmware nn engine; --checkpoint: a training checkpoint)
// over seeded start states (learn/evaluate.h: as deployed on SITL's sensors and estimator, under the neural module's
// safety envelope; or --ideal); success rate, envelope trips, hover error, time to reach.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "command.h"
#include "data_files.h"
#include "json_out.h"
#include "tflite_policy.h"
#include "learn/checkpoint.h"
#include "learn/evaluate.h"
#include "learn/position_task.h"
#include "modules/neural_control/neural_control_params.h"
#include "nn/nn.h"
#include "sim/robot_config.h"

namespace nnfc::cli {
namespace {

struct EvalArgs {
  // The shipped x500 and its task by default, as `nnfc fly` flies the x500 (README: `nnfc eval --policy F`).
  std::string robot = data_file("configs/robots/x500.yaml"), task = data_file("configs/tasks/position.yaml");
  std::string policy, checkpoint, starts_csv, trace_csv, observations_csv;
  int trace_start = 0;
  std::optional<double> rate;
  std::optional<int> substeps, starts;
  std::optional<std::uint64_t> seed;
  bool json = false;
  bool ideal = false;
  bool no_envelope = false;
  bool no_hover_thrust_estimate = false;
};

int run_eval(const EvalArgs& a) {
  const auto robot = sim::load_robot_config(a.robot);
  const auto task = learn::load_task_config(a.task);
  learn::EvalOptions eo = learn::eval_options(task);
  eo.deployed = !a.ideal;
  eo.envelope = !a.no_envelope;
  eo.hover_thrust_estimate = !a.no_hover_thrust_estimate;
  if (a.rate) {
    eo.rate_hz = *a.rate;
    eo.substeps = 1;
  }
  if (a.substeps) eo.substeps = *a.substeps;
  if (a.starts) eo.starts = *a.starts;
  if (a.seed) eo.seed = *a.seed;
  if (!a.trace_csv.empty()) eo.trace_start = a.trace_start;
  const learn::BatchPolicy policy =
      a.checkpoint.empty() ? tflite_batch_policy(a.policy) : learn::dense_policy(learn::load_policy(a.checkpoint));
  const std::string& label = a.checkpoint.empty() ? a.policy : a.checkpoint;
  eo.observations_every = a.observations_csv.empty() ? 0 : 10;
  const auto r = learn::evaluate_position(robot, task, policy, eo);
  if (!a.observations_csv.empty()) {
    std::FILE* f = std::fopen(a.observations_csv.c_str(), "w");
    if (!f) throw std::runtime_error(a.observations_csv + ": cannot write");
    std::fprintf(f,
                 "# observations the policy saw (every 10th control step of every start): nnfc export --calibration\n");
    for (const auto& o : r.observations) {
      for (std::size_t k = 0; k < o.size(); ++k) std::fprintf(f, k ? ",%.7g" : "%.7g", o[k]);
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  }
  if (!a.trace_csv.empty()) {
    std::FILE* f = std::fopen(a.trace_csv.c_str(), "w");
    if (!f) throw std::runtime_error(a.trace_csv + ": cannot write");
    std::fprintf(f, "t,ex,ey,ez,r00,r01,r02,r10,r11,r12,vx,vy,vz,wx,wy,wz,a0,a1,a2,a3\n");
    for (const auto& row : r.trace) {
      for (std::size_t k = 0; k < row.size(); ++k) std::fprintf(f, k ? ",%.5g" : "%.5g", row[k]);
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  }
  if (!a.starts_csv.empty()) {
    std::FILE* f = std::fopen(a.starts_csv.c_str(), "w");
    if (!f) throw std::runtime_error(a.starts_csv + ": cannot write");
    std::fprintf(
        f,
        "start,distance_m,tilt_deg,yaw_error_deg,speed_mps,closing_speed_mps,max_tilt_deg,time_to_reach_s,min_distance_"
        "after_reach_s_m,hover_error_m,crashed,envelope_fault_s,envelope_fault_step,envelope_fault\n");
    for (int i = 0; i < r.starts; ++i) {
      const auto& s = r.per_start[static_cast<std::size_t>(i)];
      std::fprintf(
          f, "%d,%.3f,%.2f,%.2f,%.3f,%.3f,%.1f,%.3f,%.4f,%.4f,%d,%.3f,%d,%s\n", i, s.distance, s.tilt_deg,
          s.yaw_error_deg, s.speed, s.closing_speed, s.max_tilt_deg, r.time_to_reach[static_cast<std::size_t>(i)],
          s.min_distance_after_reach_s, s.hover_error, s.crashed ? 1 : 0, s.envelope_fault_s, s.envelope_fault_step,
          s.envelope_fault ? neural_control::fault_reason(static_cast<neural_control::Fault>(s.envelope_fault)) : "");
    }
    std::fclose(f);
  }
  if (a.json) {
    Json j = eval_json(r);
    j["mode"] = eo.deployed ? "deployed" : "ideal";
    j["envelope"] = eo.deployed && eo.envelope;
    j["position_m"] = eo.position;
    j["speed_mps"] = eo.speed;
    j["distance_m"] = eo.distance;
    j["reach_s"] = eo.reach_s;
    j["tolerance_m"] = eo.tolerance;
    j["seed"] = eo.seed;
    j["meets_quality_bar"] = learn::meets_quality_bar(r, task);
    print_json(j);
  } else {
    if (eo.deployed)
      std::printf(
          "%s on %s, as deployed (SITL sensors and estimator, policy at %.0f Hz): %d starts up to %g m per axis "
          "and %g m/s from the target\n",
          label.c_str(), robot.name.c_str(), r.control_rate_hz, r.starts, eo.position, eo.speed);
    else
      std::printf("%s on %s, ideal (true state) at %g Hz: %d starts %g m from the target\n", label.c_str(),
                  robot.name.c_str(), eo.rate_hz, r.starts, eo.distance);
    std::printf("  success (within %g m by %g s and after%s): %d/%d = %.1f%%, crashes %d\n", eo.tolerance, eo.reach_s,
                eo.deployed && eo.envelope ? ", no envelope fault" : "", r.successes, r.starts, 100 * r.success_rate,
                r.crashes);
    if (eo.deployed && eo.envelope) {
      std::printf(
          "  envelope trips (the neural module's safety envelope, NN_* defaults; on the vehicle: failover to position "
          "mode): %d\n",
          r.envelope_trips);
      for (const auto& t : envelope_trip_reasons(r))
        std::printf("    %3d  %s (%d on the first control step)\n", t.count, t.reason.c_str(), t.at_entry);
      std::printf(
          "  starts drawn again: %d (the envelope refuses the start state with a hover command: not a start the "
          "neural mode can be given)\n",
          r.starts_redrawn);
    } else if (eo.deployed) {
      std::printf("  envelope: not run (--no-envelope)\n");
    }
    const bool any_alive = r.crashes<r.starts, any_success = r.successes> 0;
    const double NA = std::nan("");
    std::printf("  hover error over the last second (starts that did not crash): mean %s m, worst %s m\n",
                text_num(any_alive ? r.hover_error_mean : NA, 4).c_str(),
                text_num(any_alive ? r.hover_error_max : NA, 4).c_str());
    std::printf("  time to reach (successful starts): mean %s s, worst %s s\n",
                text_num(any_success ? r.time_to_reach_mean : NA, 3).c_str(),
                text_num(any_success ? r.time_to_reach_max : NA, 3).c_str());
    const auto& q = r.actuation;
    auto f4 = [](double v) { return std::isfinite(v) ? std::to_string(v).substr(0, 6) : std::string("n/a"); };
    std::printf(
        "  motor commands (starts that did not crash): std over the last %g s %s (worst %s), mean |du| per step %s, "
        "smoothness Sm %s\n",
        eo.hold_s, f4(q.hold_std).c_str(), f4(q.hold_std_max).c_str(), f4(q.mean_abs_change).c_str(),
        f4(q.smoothness).c_str());
    std::printf(
        "  motor saturation: %s%% of control steps with a motor below %.2f or above %.2f, max one-step change %s "
        "(worst start)\n",
        text_num(100 * q.saturated_fraction, 2).c_str(), metrics::kCommandFloor, metrics::kCommandCeiling,
        f4(q.max_abs_change).c_str());
    std::printf("  quality bar (success >= 95%%, hold std <= %g): %s\n", task.eval_hold_std_max,
                learn::meets_quality_bar(r, task) ? "met" : "not met");
    // The firmware's default limit on the true tilt (the envelope judges the estimated tilt now and the
    // predicted one: its trips are above).
    float max_tilt = 0;
    for (const auto& p : neural_control::kParams)
      if (std::string_view(p.name) == "NN_MAX_TILT") max_tilt = p.def;
    int over = 0;
    float worst_tilt = 0;
    for (const auto& s : r.per_start) {
      over += s.max_tilt_deg > max_tilt;
      worst_tilt = std::max(worst_tilt, s.max_tilt_deg);
    }
    std::printf(
        "  tilt: worst %.0f deg; %d starts beyond %.0f deg (NN_MAX_TILT, where the firmware's neural mode fails "
        "over)\n",
        worst_tilt, over, max_tilt);
  }
  // Below the bar is a failed run for scripts (exit 2, as a failed `fly`), the reason on stderr.
  if (learn::meets_quality_bar(r, task)) return 0;
  std::fprintf(
      stderr,
      "nnfc eval: %s: below the quality bar: success %d/%d = %.1f%% (needs >= 95%%), hold std %s (needs <= %g)%s\n",
      label.c_str(), r.successes, r.starts, 100 * r.success_rate, text_num(r.actuation.hold_std, 4).c_str(),
      task.eval_hold_std_max, r.crashes == r.starts ? "; every start crashed" : "");
  return 2;
}

RegisterCommand reg{
    "eval", "Fly a policy (.tflite, or a checkpoint) over seeded starts: success rate, hover error, time to reach",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<EvalArgs>();
      sub.add_option("--robot", a->robot, "robot config (configs/robots/*.yaml)")->capture_default_str();
      sub.add_option("--task", a->task, "task config (configs/tasks/*.yaml)")->capture_default_str();
      auto* pol = sub.add_option("--policy", a->policy, "policy to fly (.tflite, run by the firmware nn engine)");
      auto* ckpt = sub.add_option("--checkpoint", a->checkpoint, "a training checkpoint instead (nnfc train's .ckpt)");
      pol->excludes(ckpt);
      ckpt->excludes(pol);
      sub.add_flag("--ideal", a->ideal,
                   "the policy on the true state at the task's rate, starts --distance away (the training view)");
      sub.add_flag("--no-envelope", a->no_envelope,
                   "deployed eval without the neural module's safety envelope (by default a start it fails over counts "
                   "as failed)");
      sub.add_flag("--no-hover-thrust-estimate", a->no_hover_thrust_estimate,
                   "deployed eval with the estimator's hover thrust estimate off (HTE_TAU 0): the policy's newtons "
                   "unscaled");
      sub.add_option("--rate", a->rate,
                     "ideal eval: policy rate in Hz (default: the task's; physics then steps once per policy step)")
          ->check(CLI::Range(1.0, 10000.0));
      sub.add_option("--substeps", a->substeps, "physics steps per policy step")->check(CLI::Range(1, 1000));
      sub.add_option("--starts", a->starts, "number of seeded starts (default: the task's eval.starts)")
          ->check(CLI::Range(1, 1000000));
      sub.add_option("--seed", a->seed, "seed of the start states");
      sub.add_flag("--json", a->json, "one JSON object");
      sub.add_option("--trace-csv", a->trace_csv,
                     "write the observations and actions of one start (--trace-start) per policy step");
      sub.add_option("--trace-start", a->trace_start, "which start --trace-csv records (default 0)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option(
          "--observations-csv", a->observations_csv,
          "write the observations the policy saw (every 10th control step): a calibration set for export --int8");
      sub.add_option(
          "--starts-csv", a->starts_csv,
          "write one row per start (initial tilt, yaw, speed; time to reach, hover error, crash, envelope fault)");
      return [a] {
        if (a->policy.empty() && a->checkpoint.empty())
          throw std::invalid_argument("--policy F.tflite (or --checkpoint F.ckpt) is required");
        const std::string opt = a->checkpoint.empty() ? "--policy" : "--checkpoint";
        const std::string& file = a->checkpoint.empty() ? a->policy : a->checkpoint;
        if (std::filesystem::is_directory(file))
          throw std::invalid_argument(opt + " " + file + ": is a folder, not a file");
        if (!std::filesystem::exists(file)) throw std::invalid_argument(opt + " " + file + ": no such file");
        if (a->rate && !a->ideal)
          throw std::invalid_argument("--rate: only with --ideal (the deployed eval runs at the firmware's rate)");
        if (a->no_envelope && a->ideal)
          throw std::invalid_argument("--no-envelope: only for the deployed eval (the ideal one runs no envelope)");
        if (a->no_hover_thrust_estimate && a->ideal)
          throw std::invalid_argument("--no-hover-thrust-estimate: only for the deployed eval");
        if (a->substeps && !a->ideal) throw std::invalid_argument("--substeps: only with --ideal");
        if (a->starts && a->trace_start >= *a->starts)
          throw std::invalid_argument("--trace-start " + std::to_string(a->trace_start) + ": only " +
                                      std::to_string(*a->starts) + " starts");
        return run_eval(*a);
      };
    }};

}  // namespace
}  // namespace nnfc::cli
