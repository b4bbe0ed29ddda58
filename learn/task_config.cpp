#include "learn/task_config.h"

#include "sim/config_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace nnfc::learn {

namespace {

struct Ctx {
  std::string source;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw TaskConfigError(source + ": " + key + ": " + what);
  }
};

// Reads known keys of one mapping and rejects the rest.
class Section {
 public:
  Section(const Ctx& ctx, const YAML::Node& node, std::string prefix)
      : ctx_(ctx), node_(node), prefix_(std::move(prefix)) {
    if (node_ && !node_.IsNull() && !node_.IsMap())
      ctx_.fail(prefix_.empty() ? "(top level)" : prefix_, "expected a mapping");
  }
  ~Section() noexcept(false) {
    if (std::uncaught_exceptions()) return;
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const auto k = kv.first.as<std::string>();
      if (!seen_.count(k)) ctx_.fail(key(k), "unknown key");
    }
  }
  template <class T>
  void get(const std::string& k, T& out, double lo = -INFINITY, double hi = INFINITY) {
    seen_.insert(k);
    if (!node_ || !node_.IsMap() || !node_[k]) return;
    try {
      out = node_[k].as<T>();
    } catch (const YAML::Exception&) {
      ctx_.fail(key(k), "wrong type");
    }
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const double v = static_cast<double>(out);
      if (!std::isfinite(v) || v < lo || v > hi) {
        std::ostringstream s;
        s << "value " << v << " outside [" << lo << ", " << hi << "]";
        ctx_.fail(key(k), s.str());
      }
    }
  }
  Section sub(const std::string& k) {
    seen_.insert(k);
    return Section(ctx_, node_ && node_.IsMap() ? node_[k] : YAML::Node(), key(k));
  }
  std::string key(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }
  const YAML::Node& node() const { return node_; }

 private:
  const Ctx& ctx_;
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> seen_;
};

Activation parse_activation(const Ctx& ctx, const std::string& key, const std::string& s) {
  if (s == "relu") return Activation::Relu;
  if (s == "tanh") return Activation::Tanh;
  if (s == "elu") return Activation::Elu;
  ctx.fail(key, "unknown activation '" + s + "' (relu, tanh, elu)");
}

}  // namespace

TaskConfig parse_task_config(const std::string& text, const std::string& source) {
  Ctx ctx{source};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ctx.fail("(yaml)", e.what());
  }
  TaskConfig c;
  c.source = source;
  Section top(ctx, root, "");
  std::string task = "position";
  top.get("task", task);
  if (task != "position") ctx.fail("task", "unknown task '" + task + "' (only 'position')");
  top.get("policy_rate_hz", c.policy_rate_hz, 1, 10000);
  top.get("sim_substeps", c.sim_substeps, 1, 100);
  top.get("episode_s", c.episode_s, 0.1, 3600);
  top.get("crash_distance", c.crash_distance, 0.1, 1000);
  top.get("crash_tilt_deg", c.crash_tilt_deg, 1, 180);
  top.get("heading_slew_deg_s", c.heading_slew_deg_s, 0, 3600);
  top.get("extf_k", c.extf_k, 0, 100);
  top.get("extf_tau_s", c.extf_tau_s, 0.001, 10);
  top.get("extf_tilt", c.extf_tilt, 0, 2);
  top.get("extf_with_wind_ramp", c.extf_with_wind_ramp);
  top.get("envelope_termination", c.envelope_termination);
  if (top.node()["envelope_margin"] && top.node()["envelope_margin"].IsScalar()) {
    double all = 1.0;
    top.get("envelope_margin", all, 0.1, 1);
    c.envelope_margin = {all, all, all, all, all};
  } else {
    auto m = top.sub("envelope_margin");
    m.get("tilt", c.envelope_margin.tilt, 0.1, 1);
    m.get("rates", c.envelope_margin.rates, 0.1, 1);
    m.get("speed", c.envelope_margin.speed, 0.1, 1);
    m.get("position", c.envelope_margin.position, 0.1, 1);
    m.get("thrust", c.envelope_margin.thrust, 0.1, 1);
  }
  {
    auto a = top.sub("action");
    a.get("thrust_min", c.thrust_min, 0, 1000);
    a.get("thrust_max", c.thrust_max, 0, 1000);
    if (c.thrust_max <= c.thrust_min) ctx.fail("action.thrust_max", "must exceed thrust_min");
  }
  {
    auto s = top.sub("init");
    s.get("position", c.init.position, 0, 100);
    s.get("roll_pitch_deg", c.init.roll_pitch_deg, 0, 90);
    s.get("yaw_deg", c.init.yaw_deg, 0, 180);
    s.get("velocity", c.init.velocity, 0, 100);
    s.get("rates", c.init.rates, 0, 100);
  }
  {
    auto s = top.sub("observation_noise");
    s.get("position", c.noise.position, 0, 10);
    s.get("euler", c.noise.euler, 0, 10);
    s.get("velocity", c.noise.velocity, 0, 10);
    s.get("rates", c.noise.rates, 0, 10);
  }
  {
    auto s = top.sub("randomization");
    s.get("mass", c.randomization.mass, 0, 0.9);
    s.get("inertia", c.randomization.inertia, 0, 0.9);
    s.get("thrust_coefficient", c.randomization.thrust_coefficient, 0, 0.9);
    s.get("motor_time_constant", c.randomization.motor_time_constant, 0, 0.9);
    s.get("obs_noise_scale_min", c.randomization.obs_noise_scale_min, 0, 100);
    s.get("obs_noise_scale_max", c.randomization.obs_noise_scale_max, 0, 100);
    s.get("latency_max_substeps", c.randomization.latency_max_substeps, 0, 100);
    s.get("obs_latency_min_steps", c.randomization.obs_latency_min_steps, 0, 16);
    s.get("obs_latency_max_steps", c.randomization.obs_latency_max_steps, 0, 16);
    s.get("wind_force_std", c.randomization.wind_force_std, 0, 100);
    s.get("wind_ramp_start_steps", c.randomization.wind_ramp_start_steps, 0, 1e12);
    s.get("wind_ramp_end_steps", c.randomization.wind_ramp_end_steps, 0, 1e12);
    if (c.randomization.wind_ramp_end_steps < c.randomization.wind_ramp_start_steps)
      ctx.fail("randomization.wind_ramp_end_steps", "must be >= wind_ramp_start_steps");
    if (c.randomization.obs_latency_max_steps < c.randomization.obs_latency_min_steps)
      ctx.fail("randomization.obs_latency_max_steps", "must be >= obs_latency_min_steps");
    if (c.randomization.obs_noise_scale_max < c.randomization.obs_noise_scale_min)
      ctx.fail("randomization.obs_noise_scale_max", "must be >= obs_noise_scale_min");
    if (c.randomization.latency_max_substeps > c.sim_substeps)
      ctx.fail("randomization.latency_max_substeps", "must be <= sim_substeps");
  }
  {
    auto s = top.sub("reward");
    auto& r = c.reward;
    s.get("pos_far_weight", r.pos_far_weight, 0, 1e3);
    s.get("pos_far_scale", r.pos_far_scale, 1e-4, 1e3);
    s.get("pos_near_weight", r.pos_near_weight, 0, 1e3);
    s.get("pos_near_scale", r.pos_near_scale, 1e-4, 1e3);
    s.get("pos_linear_weight", r.pos_linear_weight, 0, 1e3);
    s.get("pos_arrive_weight", r.pos_arrive_weight, 0, 1e3);
    s.get("pos_arrive_radius", r.pos_arrive_radius, 1e-4, 1e3);
    s.get("ori_weight", r.ori_weight, 0, 1e3);
    s.get("ori_scale", r.ori_scale, 1e-4, 1e3);
    s.get("tilt_weight", r.tilt_weight, 0, 1e3);
    s.get("tilt_scale", r.tilt_scale, 1e-4, 1e3);
    s.get("yaw_weight", r.yaw_weight, 0, 1e3);
    s.get("yaw_scale", r.yaw_scale, 1e-4, 1e3);
    s.get("yaw_linear_weight", r.yaw_linear_weight, 0, 1e3);
    s.get("lin_vel_weight", r.lin_vel_weight, 0, 1e3);
    s.get("ang_vel_weight", r.ang_vel_weight, 0, 1e3);
    s.get("action_weight", r.action_weight, 0, 1e3);
    s.get("action_rate_weight", r.action_rate_weight, 0, 1e3);
    s.get("action_jump_weight", r.action_jump_weight, 0, 1e3);
    s.get("action_jump_limit", r.action_jump_limit, 0, 2);
    s.get("crash_penalty", r.crash_penalty, 0, 1e6);
  }
  {
    auto s = top.sub("train");
    s.get("num_envs", c.num_envs, 1, 1 << 20);
    s.get("max_env_steps", c.max_env_steps, 1, 1e13);
    s.get("max_minutes", c.max_minutes, 0, 1e5);
    s.get("checkpoint_every", c.checkpoint_every, 1, 1e9);
  }
  {
    auto s = top.sub("ppo");
    auto& p = c.ppo;
    s.get("actor_hidden", p.actor_hidden);
    s.get("critic_hidden", p.critic_hidden);
    std::string act = "relu";
    s.get("activation", act);
    p.activation = parse_activation(ctx, s.key("activation"), act);
    for (int h : p.actor_hidden)
      if (h <= 0 || h > 4096) ctx.fail(s.key("actor_hidden"), "layer sizes must be in 1..4096");
    for (int h : p.critic_hidden)
      if (h <= 0 || h > 4096) ctx.fail(s.key("critic_hidden"), "layer sizes must be in 1..4096");
    s.get("horizon", p.horizon, 1, 1e5);
    s.get("mini_epochs", p.mini_epochs, 1, 1000);
    s.get("minibatch_size", p.minibatch_size, 1, 1e8);
    s.get("gamma", p.gamma, 0, 1);
    s.get("lambda", p.lambda, 0, 1);
    s.get("clip", p.clip, 0, 10);
    s.get("clip_value", p.clip_value);
    s.get("critic_coef", p.critic_coef, 0, 1e3);
    s.get("entropy_coef", p.entropy_coef, -1e3, 1e3);
    s.get("bounds_coef", p.bounds_coef, 0, 1e3);
    s.get("lr", p.lr, 1e-9, 1);
    s.get("kl_adaptive", p.kl_adaptive);
    s.get("kl_threshold", p.kl_threshold, 1e-6, 10);
    s.get("lr_min", p.lr_min, 0, 1);
    s.get("lr_max", p.lr_max, 0, 1);
    s.get("max_grad_norm", p.max_grad_norm, 0, 1e6);
    s.get("init_log_std", p.init_log_std, -20, 5);
    s.get("learn_log_std", p.learn_log_std);
    s.get("final_log_std", p.final_log_std, -20, 5);
    s.get("log_std_schedule_iters", p.log_std_schedule_iters, 1, 1e9);
    s.get("normalize_obs", p.normalize_obs);
    s.get("normalize_value", p.normalize_value);
    s.get("normalize_advantage", p.normalize_advantage);
    s.get("value_bootstrap", p.value_bootstrap);
    s.get("threads", p.threads, 0, 256);
    s.get("seed", p.seed, 0, 1.8e19);
    double spatial_weight = 0;
    s.get("spatial_smoothness_weight", spatial_weight, 0, 1e6);
    // The perturbation: the observation noise model with each group's std times its factor here.
    ObsNoise f{1, 1, 1, 1};
    {
      auto n = s.sub("spatial_smoothness_noise");
      n.get("position", f.position, 0, 1e3);
      n.get("euler", f.euler, 0, 1e3);
      n.get("velocity", f.velocity, 0, 1e3);
      n.get("rates", f.rates, 0, 1e3);
    }
    p.spatial_weight = static_cast<float>(spatial_weight);
    p.spatial_std.clear();
    if (spatial_weight > 0) {
      p.spatial_std = observation_noise_std(c.noise);
      const std::vector<float> factor = observation_noise_std(f);  // the factors laid out alike
      for (std::size_t k = 0; k < factor.size(); ++k) p.spatial_std[k] *= factor[k];
    }
  }
  {
    auto s = top.sub("eval");
    s.get("starts", c.eval_starts, 1, 1e7);
    s.get("distance", c.eval_distance, 0, 100);
    s.get("position", c.eval_position, 0, 100);
    s.get("speed", c.eval_speed, 0, 100);
    s.get("hold_std_max", c.eval_hold_std_max, 0, 1);
    s.get("reach_s", c.eval_reach_s, 0, 3600);
    s.get("tolerance", c.eval_tolerance, 1e-4, 100);
    s.get("seed", c.eval_seed, 0, 1.8e19);
  }
  return c;
}

std::vector<float> observation_noise_std(const ObsNoise& n) {
  std::vector<float> s;
  for (int j = 0; j < 3; ++j) s.push_back(static_cast<float>(n.position));
  for (int j = 0; j < 6; ++j) s.push_back(static_cast<float>(n.euler));  // a small rotation e moves each entry by ~e
  for (int j = 0; j < 3; ++j) s.push_back(static_cast<float>(n.velocity));
  for (int j = 0; j < 3; ++j) s.push_back(static_cast<float>(n.rates));
  return s;
}

TaskConfig load_task_config(const std::string& path) {
  std::string text;
  try {
    text = sim::read_config_file(path, "task config");
  } catch (const std::runtime_error& e) {
    throw TaskConfigError(e.what());
  }
  return parse_task_config(text, path);
}

}  // namespace nnfc::learn
