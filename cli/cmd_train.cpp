// `nnfc train`: PPO on the position task in the simulator; progress, learning curve (CSV + PNG),
// checkpoints, periodic evaluation (time to quality), and at the end the .tflite and its C array.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <unistd.h>

#include "command.h"
#include "json_out.h"
#include "export/c_array.h"
#include "export/from_learn.h"
#include "export/tflite_writer.h"
#include "learn/checkpoint.h"
#include "learn/evaluate.h"
#include "learn/position_task.h"
#include "learn/ppo.h"
#include "plot/figure.h"
#include "sim/robot_config.h"

namespace nnfc::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct TrainArgs {
  std::string robot, task, out, name = "policy";
  std::optional<double> minutes;
  std::optional<long> steps;
  std::optional<int> envs;
  std::optional<std::uint64_t> seed;
  int eval_every = 20;  // the deployed eval takes about a second of the two cores
  bool stop_at_quality = false;
  bool quiet = false;
  std::string figure_format = "png";  // of curve.* and time_to_quality.*
};

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) s = 0;
  char buf[32];
  const long t = std::lround(s);
  std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

double stat(const learn::IterationStats& st, const std::string& key, double fallback = NAN) {
  for (const auto& [k, v] : st.env_stats)
    if (k == key) return v;
  return fallback;
}

void write_policy_files(const learn::DenseNet& net, const learn::TaskConfig& task, const fs::path& dir,
                        const std::string& name) {
  exporter::Network n = exporter::from_dense_net(net);
  exporter::PolicySpec spec = exporter::x500_policy_spec();
  spec.rate_hz = task.policy_rate_hz;
  spec.thrust_min_n = task.thrust_min;
  spec.thrust_max_n = task.thrust_max;
  spec.extf_k = task.extf_k;
  spec.extf_tilt = task.extf_tilt;
  n.policy = spec;
  exporter::WriteOptions wo;
  wo.description = "nnfc train (PPO, position task)";
  const auto bytes = exporter::write_tflite(n, wo);
  const std::string file = name + ".tflite";
  {
    std::ofstream f(dir / file, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error((dir / file).string() + ": write failed");
  }
  const std::string ident = exporter::c_identifier(file);
  const auto arr = exporter::to_c_array(bytes, ident, ident + ".h");
  std::ofstream(dir / (ident + ".h")) << arr.header;
  std::ofstream(dir / (ident + ".c")) << arr.source;
}

int run_train(const TrainArgs& a) {
  const auto robot = sim::load_robot_config(a.robot);
  auto task = learn::load_task_config(a.task);
  if (a.minutes) task.max_minutes = *a.minutes / 60.0;  // --max-time-s
  if (a.steps) task.max_env_steps = *a.steps;
  if (a.envs) task.num_envs = *a.envs;
  if (a.seed) task.ppo.seed = *a.seed;
  const fs::path out(a.out);
  fs::create_directories(out);

  const bool tty = isatty(fileno(stderr));
  const auto t0 = Clock::now();
  learn::PositionEnv env(robot, task, task.num_envs, task.ppo.seed, task.ppo.threads);
  learn::Ppo ppo(env, task.ppo);
  const learn::EvalOptions eo = learn::eval_options(task);
  learn::EvalOptions eo_periodic = eo;  // the quality bar's figures only: no spectral smoothness
  eo_periodic.spectral_smoothness = false;

  std::ofstream csv(out / "curve.csv");
  csv << "iteration,env_steps,wall_s,mean_return,mean_length,success,crash_rate,final_dist_m,kl,lr,mean_std,"
         "eval_success,eval_hover_error_m,eval_time_to_reach_s,eval_hold_std,t_sim,t_rollout_forward,t_train_forward,t_"
         "train_backward,t_other,spatial_loss\n";
  std::vector<double> xs, rets, ev_x, ev_s, ev_h, ev_std, ev_min;  // ev_min: wall minutes of each eval
  double tot_sim = 0, tot_fwd = 0, tot_tf = 0, tot_tb = 0, tot_other = 0, tot_eval = 0;
  double time_to_quality = -1;
  long steps_to_quality = -1;
  learn::EvalResult last_eval;
  const double max_s = task.max_minutes * 60.0;
  for (;;) {
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (wall >= max_s || (!xs.empty() && static_cast<long>(xs.back()) >= task.max_env_steps)) break;
    const auto st = ppo.iterate();
    tot_sim += st.t_sim;
    tot_fwd += st.t_rollout_forward;
    tot_tf += st.t_train_forward;
    tot_tb += st.t_train_backward;
    tot_other += st.t_other;
    std::optional<learn::EvalResult> ev;
    if (st.iteration % a.eval_every == 0) {
      const auto te = Clock::now();
      ev = learn::evaluate_position(robot, task, learn::dense_policy(ppo.export_policy()), eo_periodic);
      tot_eval += std::chrono::duration<double>(Clock::now() - te).count();
      last_eval = *ev;
    }
    const double now = std::chrono::duration<double>(Clock::now() - t0).count();
    if (ev) {
      ev_x.push_back(static_cast<double>(st.env_steps));
      ev_s.push_back(ev->success_rate);
      ev_h.push_back(ev->hover_error_mean);
      ev_std.push_back(ev->actuation.hold_std);
      ev_min.push_back(now / 60);
      if (time_to_quality < 0 && learn::meets_quality_bar(*ev, task)) {
        time_to_quality = now;
        steps_to_quality = st.env_steps;
        ppo.save((out / "quality.ckpt").string());
      }
    }
    xs.push_back(static_cast<double>(st.env_steps));
    rets.push_back(st.mean_return);
    char line[512];
    std::snprintf(line, sizeof line,
                  "%ld,%ld,%.3f,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%s,%s,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.5g\n",
                  st.iteration, st.env_steps, now, st.mean_return, st.mean_length, stat(st, "success"),
                  stat(st, "crash_rate"), stat(st, "final_dist"), st.kl, st.lr, st.mean_std,
                  ev ? std::to_string(ev->success_rate).c_str() : "",
                  ev ? std::to_string(ev->hover_error_mean).c_str() : "",
                  ev ? std::to_string(ev->time_to_reach_mean).c_str() : "",
                  ev ? std::to_string(ev->actuation.hold_std).c_str() : "", st.t_sim, st.t_rollout_forward,
                  st.t_train_forward, st.t_train_backward, st.t_other, st.spatial_loss);
    csv << line;
    csv.flush();
    if (st.iteration % task.checkpoint_every == 0) ppo.save((out / "checkpoint.ckpt").string());
    if (!a.quiet) {
      const double frac = std::min(1.0, std::max(now / max_s, static_cast<double>(st.env_steps) / task.max_env_steps));
      const double eta = frac > 0 ? now / frac - now : 0;
      if (tty) {  // a bar redrawn in place
        const int width = 24, filled = static_cast<int>(frac * width);
        std::string bar(filled, '#');
        bar.resize(width, '.');
        std::fprintf(
            stderr,
            "\r[%s] %3.0f%% %s ETA %s it %ld %.1fM steps ret %.1f len %.0f succ %.2f crash %.2f eval %.2f std %.3f  ",
            bar.c_str(), frac * 100, hms(now).c_str(), hms(eta).c_str(), st.iteration, st.env_steps / 1e6,
            st.mean_return, st.mean_length, stat(st, "success", 0), stat(st, "crash_rate", 0), last_eval.success_rate,
            last_eval.actuation.hold_std);
      } else if (ev) {  // a log (CI, a file): one line per evaluation
        std::fprintf(stderr,
                     "nnfc train: %3.0f%% %s ETA %s it %ld %.1fM steps ret %.1f eval success %.2f hold std %s\n",
                     frac * 100, hms(now).c_str(), hms(eta).c_str(), st.iteration, st.env_steps / 1e6, st.mean_return,
                     ev->success_rate, text_num(ev->actuation.hold_std, 3).c_str());
      }
    }
    if (a.stop_at_quality && time_to_quality >= 0) break;
  }
  if (!a.quiet && tty) std::fprintf(stderr, "\n");
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ppo.save((out / "checkpoint.ckpt").string());
  const learn::DenseNet policy = ppo.export_policy();
  const auto final_eval = learn::evaluate_position(robot, task, learn::dense_policy(policy), eo);
  write_policy_files(policy, task, out, a.name);
  // The exported policy is what ships: when it meets the bar and no periodic eval did, the bar is met now.
  const long final_steps = xs.empty() ? 0 : static_cast<long>(xs.back());
  const bool final_meets_bar = learn::meets_quality_bar(final_eval, task);
  if (time_to_quality < 0 && final_meets_bar) {
    time_to_quality = wall;
    steps_to_quality = final_steps;
  }
  if (ev_x.empty() || static_cast<long>(ev_x.back()) != final_steps) {
    ev_x.push_back(static_cast<double>(final_steps));
    ev_s.push_back(final_eval.success_rate);
    ev_h.push_back(final_eval.hover_error_mean);
    ev_std.push_back(final_eval.actuation.hold_std);
    ev_min.push_back(wall / 60);
  }

  plot::Figure fig;
  fig.title = "nnfc train: " + robot.name;
  fig.xlabel = "env steps";
  const std::string curve = "curve." + a.figure_format, ttq_name = "time_to_quality." + a.figure_format;
  fig.add_axes("mean episode return", "return").add_series("PPO", xs, rets);
  auto& ax2 = fig.add_axes("deployed evaluation success rate (steps up to 2 m per axis, 5 cm by 2 s)", "success rate");
  ax2.add_series("success", ev_x, ev_s).markers = true;
  ax2.ylim = std::make_pair(-0.04, 1.04);
  fig.add_axes("evaluation hover error (mean over the last second)", "error [m]")
      .add_series("hover error", ev_x, ev_h)
      .markers = true;
  auto& ax4 = fig.add_axes("evaluation motor-command std over the last 2 s", "std [0..1]");
  ax4.add_series("hold std", ev_x, ev_std).markers = true;
  if (!ev_x.empty())
    ax4.add_series("bar", {0.0, ev_x.back()}, {task.eval_hold_std_max, task.eval_hold_std_max}, plot::Color{90, 90, 90},
                   true);
  try {
    fig.save((out / curve).string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nnfc train: warning: %s: %s\n", curve.c_str(), e.what());
  }

  // Time to quality: the same evaluations against wall-clock time, with the bar.
  plot::Figure ttq;
  ttq.title = "nnfc train: " + robot.name + ", evaluation success against wall time";
  ttq.xlabel = "wall time [min]";
  auto& q = ttq.add_axes("deployed eval success rate (within 5 cm by 2 s and after)", "success rate");
  q.add_series("success", ev_min, ev_s).markers = true;
  if (!ev_min.empty()) q.add_series("95% bar", {0.0, ev_min.back()}, {0.95, 0.95}, plot::Color{90, 90, 90}, true);
  q.ylim = std::make_pair(-0.04, 1.04);
  auto& q2 = ttq.add_axes("motor-command std while holding", "std [0..1]");
  q2.add_series("hold std", ev_min, ev_std).markers = true;
  if (!ev_min.empty())
    q2.add_series("bar", {0.0, ev_min.back()}, {task.eval_hold_std_max, task.eval_hold_std_max},
                  plot::Color{90, 90, 90}, true);
  try {
    ttq.save((out / ttq_name).string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nnfc train: warning: %s: %s\n", ttq_name.c_str(), e.what());
  }

  {
    Json js;
    js["robot"] = robot.name;
    js["iterations"] = ppo.iteration();
    js["env_steps"] = final_steps;
    js["wall_s"] = wall;
    // Never reached: null (not -1).
    js["time_to_quality_s"] = time_to_quality >= 0 ? Json(time_to_quality) : Json();
    js["steps_to_quality"] = steps_to_quality >= 0 ? Json(steps_to_quality) : Json();
    js["time_s"] = Json{{"simulation", tot_sim},    {"rollout_forward", tot_fwd}, {"train_forward", tot_tf},
                        {"train_backward", tot_tb}, {"other", tot_other},         {"eval", tot_eval}};
    js["final_eval"] = eval_json(final_eval);
    std::ofstream f(out / "summary.json");
    f << js.dump(-1, ' ', false, Json::error_handler_t::replace) << "\n";
    if (!f) throw std::runtime_error((out / "summary.json").string() + ": cannot write");
  }
  std::printf("trained %ld iterations, %.1fM env steps in %s (%.0f steps/s)\n", ppo.iteration(),
              (xs.empty() ? 0 : xs.back()) / 1e6, hms(wall).c_str(), (xs.empty() ? 0 : xs.back()) / wall);
  std::printf(
      "time: simulation %.1f s, rollout forward %.1f s, train forward %.1f s, train backward %.1f s, other %.1f s, "
      "eval %.1f s\n",
      tot_sim, tot_fwd, tot_tf, tot_tb, tot_other, tot_eval);
  if (time_to_quality >= 0)
    std::printf(
        "quality bar (deployed eval success >= 95%%, hold std <= %g) first reached at %.1f s, %.1fM env steps\n",
        task.eval_hold_std_max, time_to_quality, steps_to_quality / 1e6);
  else
    std::printf("quality bar (deployed eval success >= 95%%, hold std <= %g) not reached\n", task.eval_hold_std_max);
  std::printf("final eval: %s\n", eval_json(final_eval).dump().c_str());
  std::printf("wrote %s/{%s.tflite, %s_tflite.{c,h}, checkpoint.ckpt, curve.csv, %s, %s, summary.json}\n",
              out.string().c_str(), a.name.c_str(), a.name.c_str(), curve.c_str(), ttq_name.c_str());
  // As eval's: a policy below the quality bar is written, and the run did not reach its purpose.
  if (final_meets_bar) return 0;
  if (time_to_quality >= 0) std::printf("the final policy is below the quality bar\n");
  return 2;
}

RegisterCommand reg{
    "train", "Train a policy with PPO in the simulator (position task) and export it", [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<TrainArgs>();
      sub.add_option("--robot", a->robot, "robot config (configs/robots/*.yaml)")->required();
      sub.add_option("--task", a->task, "task config (configs/tasks/*.yaml)")->required();
      sub.add_option("-o,--out", a->out, "output folder")->required();
      sub.add_option("--name", a->name,
                     "base name of the exported policy files (a plain file name: written into --out)");
      sub.add_option("--max-time-s", a->minutes, "wall-clock limit, s (overrides train.max_minutes)")
          ->check(positive_number());
      sub.add_option("--steps", a->steps, "env-step limit (overrides train.max_env_steps)")->check(positive_number());
      sub.add_option("--envs", a->envs, "parallel environments (overrides train.num_envs)")
          ->check(CLI::Range(1, 65536));
      sub.add_option("--seed", a->seed, "seed (overrides ppo.seed)");
      sub.add_option("--eval-every", a->eval_every, "evaluate every N iterations")->check(positive_number());
      sub.add_flag("--stop-at-quality", a->stop_at_quality,
                   "stop once the evaluation meets the quality bar (95% success, smooth hold)");
      sub.add_flag("--quiet", a->quiet, "no progress (a bar on a terminal, otherwise a line per evaluation)");
      sub.add_option("--figure-format", a->figure_format, "format of curve.* and time_to_quality.*")
          ->capture_default_str()
          ->check(CLI::IsMember({"png", "svg", "pdf"}));
      return [a] {
        // --name is a base name inside --out: no folder, no "..", nothing that would land outside it.
        const fs::path n(a->name);
        if (a->name.empty() || a->name == "." || a->name == ".." || n.has_parent_path() || n.is_absolute() ||
            a->name.find_first_of("/\\") != std::string::npos)
          throw std::invalid_argument("--name '" + a->name + "': a plain file name (no folders), written into --out");
        if (fs::exists(a->out) && !fs::is_directory(a->out))
          throw std::invalid_argument("--out " + a->out + ": not a folder");
        return run_train(*a);
      };
    }};

}  // namespace
}  // namespace nnfc::cli
