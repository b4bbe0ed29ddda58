#include "learn/evaluate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "learn/position_task.h"
#include "sim/batch.h"
#include "sim/motor_model.h"

namespace nnfc::learn {

BatchPolicy dense_policy(const DenseNet& net) {
  return [net](const float* obs, int n, float* act) {
    std::vector<float> x(kObsSize);
    for (int i = 0; i < n; ++i) {
      x.assign(obs + static_cast<std::size_t>(i) * kObsSize, obs + static_cast<std::size_t>(i + 1) * kObsSize);
      const auto y = net(x);
      for (int j = 0; j < kActSize; ++j) act[static_cast<std::size_t>(i) * kActSize + j] = y[j];
    }
  };
}

EvalOptions eval_options(const TaskConfig& task) {
  EvalOptions o;
  o.rate_hz = task.policy_rate_hz;
  o.substeps = task.sim_substeps;
  o.starts = task.eval_starts;
  o.distance = task.eval_distance;
  o.reach_s = task.eval_reach_s;
  o.tolerance = task.eval_tolerance;
  o.duration_s = task.episode_s;
  o.seed = task.eval_seed;
  return o;
}

EvalResult evaluate_position(const sim::RobotConfig& robot, const TaskConfig& task, const BatchPolicy& policy,
                             const EvalOptions& opt) {
  const int n = opt.starts;
  sim::SimOptions so;
  so.dt = 1.0 / (opt.rate_hz * opt.substeps);
  so.ground = false;
  so.disturbances = false;
  sim::Batch batch(robot, n, so, 1, 0);
  const double hover_n = sim::hover_thrust_per_motor(robot, so.gravity);
  const float hover_speed = static_cast<float>(std::sqrt(hover_n / sim::thrust_coefficient(robot.motors[0])));
  EvalResult r;
  r.per_start.resize(n);
  for (int i = 0; i < n; ++i) {
    Rng rng(opt.seed, 0xE7A1ull, static_cast<std::uint64_t>(i));
    auto s = sample_start(task, rng, hover_speed);
    // Exactly `distance` from the target, uniform direction.
    Eigen::Vector3f dir;
    do {
      dir = {rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f)};
    } while (dir.squaredNorm() > 1.f || dir.squaredNorm() < 1e-4f);
    s.position = dir.normalized() * static_cast<float>(opt.distance);
    batch.reset(i, s);
    auto& ps = r.per_start[i];
    const Eigen::Vector3f down = s.attitude * Eigen::Vector3f::UnitZ();
    ps.tilt_deg = std::acos(std::clamp(down.z(), -1.f, 1.f)) * 57.29578f;
    const Eigen::Vector3f fwd = s.attitude * Eigen::Vector3f::UnitX();
    // Heading error as the policy sees it: ENU yaw (0 = east, counter-clockwise) = 90 deg - NED heading.
    ps.yaw_error_deg = std::remainder(90.f - std::atan2(fwd.y(), fwd.x()) * 57.29578f, 360.f);
    ps.speed = s.velocity.norm();
    ps.closing_speed = -s.velocity.dot(dir.normalized());
  }
  const int steps = static_cast<int>(std::lround(opt.duration_s * opt.rate_hz));
  const int last_second = static_cast<int>(std::lround(opt.rate_hz));
  const float tmin = static_cast<float>(task.thrust_min), tmax = static_cast<float>(task.thrust_max);
  std::vector<float> obs(static_cast<std::size_t>(n) * kObsSize), act(static_cast<std::size_t>(n) * kActSize),
      thrust(static_cast<std::size_t>(n) * kActSize);
  std::vector<int> last_outside(n, -1);
  std::vector<double> hover_sum(n, 0.0);
  std::vector<bool> crashed(n, false);
  std::vector<double> min_after(n, 1e9);
  const int reach_step = static_cast<int>(std::lround(opt.reach_s * opt.rate_hz)) - 1;
  const float target[3] = {0, 0, 0};
  using F = sim::Batch::Field;
  auto observe_all = [&] {
    for (int i = 0; i < n; ++i) {
      const float p[3] = {batch.field(F::kPx)[i], batch.field(F::kPy)[i], batch.field(F::kPz)[i]};
      const float v[3] = {batch.field(F::kVx)[i], batch.field(F::kVy)[i], batch.field(F::kVz)[i]};
      const float q[4] = {batch.field(F::kQw)[i], batch.field(F::kQx)[i], batch.field(F::kQy)[i], batch.field(F::kQz)[i]};
      const float w[3] = {batch.field(F::kWx)[i], batch.field(F::kWy)[i], batch.field(F::kWz)[i]};
      make_observation(target, p, v, q, w, obs.data() + static_cast<std::size_t>(i) * kObsSize);
    }
  };
  observe_all();
  for (int t = 0; t < steps; ++t) {
    policy(obs.data(), n, act.data());
    if (opt.trace_start >= 0 && opt.trace_start < n) {
      std::array<float, 20> row{};
      row[0] = static_cast<float>(t / opt.rate_hz);
      for (int k = 0; k < kObsSize; ++k) row[1 + k] = obs[static_cast<std::size_t>(opt.trace_start) * kObsSize + k];
      for (int k = 0; k < kActSize; ++k) row[16 + k] = act[static_cast<std::size_t>(opt.trace_start) * kActSize + k];
      r.trace.push_back(row);
    }
    for (std::size_t k = 0; k < act.size(); ++k) thrust[k] = action_to_thrust(act[k], tmin, tmax);
    batch.set_thrusts(thrust);
    for (int s = 0; s < opt.substeps; ++s) batch.step();
    observe_all();
    for (int i = 0; i < n; ++i) {
      const float* o = obs.data() + static_cast<std::size_t>(i) * kObsSize;
      const double d = std::sqrt(double(o[0]) * o[0] + double(o[1]) * o[1] + double(o[2]) * o[2]);
      if (!(d < task.crash_distance)) crashed[i] = true;
      if (!(d <= opt.tolerance)) last_outside[i] = t;
      if (t >= steps - last_second) hover_sum[i] += d;
      if (t >= reach_step) min_after[i] = std::min(min_after[i], d);
      const float cos_tilt = o[3] * o[7] - o[4] * o[6];
      auto& mt = r.per_start[i].max_tilt_deg;
      mt = std::max(mt, std::acos(std::clamp(cos_tilt, -1.f, 1.f)) * 57.29578f);
    }
  }
  r.starts = n;
  r.time_to_reach.resize(n);
  double reach_sum = 0;
  for (int i = 0; i < n; ++i) {
    // Samples are taken after each policy step: sample t is at time (t + 1) / rate.
    const double reach = last_outside[i] >= steps - 1 ? -1.0 : (last_outside[i] + 2) / opt.rate_hz;
    r.time_to_reach[i] = crashed[i] ? -1.0 : reach;
    const double hover = hover_sum[i] / last_second;
    if (!crashed[i]) {  // crashes are counted apart; their distances would swamp the mean
      r.hover_error_mean += hover;
      r.hover_error_max = std::max(r.hover_error_max, hover);
    }
    r.per_start[i].hover_error = hover;
    r.per_start[i].min_distance_after_reach_s = min_after[i];
    r.per_start[i].crashed = crashed[i];
    if (crashed[i]) ++r.crashes;
    if (!crashed[i] && reach >= 0 && reach <= opt.reach_s + 1e-9) {
      ++r.successes;
      reach_sum += reach;
      r.time_to_reach_max = std::max(r.time_to_reach_max, reach);
    }
  }
  if (n > r.crashes) r.hover_error_mean /= n - r.crashes;
  r.success_rate = n ? static_cast<double>(r.successes) / n : 0;
  r.time_to_reach_mean = r.successes ? reach_sum / r.successes : 0;
  return r;
}

std::string EvalResult::to_json() const {
  std::ostringstream s;
  s.precision(6);
  s << "{\"starts\": " << starts << ", \"successes\": " << successes << ", \"success_rate\": " << success_rate
    << ", \"crashes\": " << crashes << ", \"hover_error_mean_m\": " << hover_error_mean
    << ", \"hover_error_max_m\": " << hover_error_max << ", \"time_to_reach_mean_s\": " << time_to_reach_mean
    << ", \"time_to_reach_max_s\": " << time_to_reach_max << "}";
  return s.str();
}

}  // namespace nnfc::learn
