#include "learn/evaluate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/thrust_curve.h"
#include "learn/position_task.h"
#include "learn/thread_pool.h"
#include "modules/neural_control/action_mapping.h"
#include "modules/neural_control/envelope.h"
#include "modules/neural_control/neural_control_params.h"
#include "modules/neural_control/observation.h"
#include "sim/batch.h"
#include "sim/motor_model.h"
#include "sitl/sitl.h"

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
  o.position = task.eval_position;
  o.speed = task.eval_speed;
  o.extf_k = task.extf_k;
  o.extf_tilt = task.extf_tilt;
  return o;
}

bool meets_quality_bar(const EvalResult& r, const TaskConfig& task) {
  return r.success_rate >= 0.95 && r.actuation.hold_std <= task.eval_hold_std_max;
}

namespace {

float tilt_deg_of(const Eigen::Quaternionf& q) {
  const Eigen::Vector3f down = q * Eigen::Vector3f::UnitZ();
  return std::acos(std::clamp(down.z(), -1.f, 1.f)) * 57.29578f;
}
// Heading error as the policy sees it: ENU yaw (0 = east, counter-clockwise) = 90 deg - NED heading.
float yaw_error_deg_of(const Eigen::Quaternionf& q) {
  const Eigen::Vector3f fwd = q * Eigen::Vector3f::UnitX();
  return std::remainder(90.f - std::atan2(fwd.y(), fwd.x()) * 57.29578f, 360.f);
}

EvalResult evaluate_ideal(const sim::RobotConfig& robot, const TaskConfig& task, const BatchPolicy& policy,
                          const EvalOptions& opt);

// Means over the starts once every start is scored (hover error over the ones that did not crash).
void finish_totals(EvalResult& r, double reach_sum, double rate_hz, const std::vector<metrics::ActuationQuality>& qs) {
  if (r.starts > r.crashes) r.hover_error_mean /= r.starts - r.crashes;
  r.success_rate = r.starts ? static_cast<double>(r.successes) / r.starts : 0;
  r.time_to_reach_mean = r.successes ? reach_sum / r.successes : 0;
  r.control_rate_hz = rate_hz;
  r.actuation = metrics::average(qs);
}

// One start flown on the SITL board with only its estimator running: the vehicle, IMU and estimate
// models and the estimator module are the ones `nnfc fly` flies with, and the policy sees what the
// neural module would build from the estimator's topics, on every vehicle_angular_velocity publish.
struct DeployedStart {
  std::unique_ptr<sitl::Sitl> board;
  core::Subscription<msg::vehicle_angular_velocity_s> av;
  core::Subscription<msg::vehicle_attitude_s> att;
  core::Subscription<msg::vehicle_local_position_s> lpos;
  bool ready = false;  // an observation for this step is in obs
  bool crashed = false;
  neural_control::Envelope envelope;
  neural_control::TiltRate tilt_rate;  // the tilt's turn (observation.h), as the module keeps it
  neural_control::Fault fault = neural_control::Fault::kNone;  // the first; the envelope is not run after it
  uint64_t last_step_us = 0;  // the envelope's dt, from the board's clock as the module takes it
  float dt = 0;
  float hold_yaw = 0;  // NED heading the policy holds: the estimate's at entry, then NN_YAW_SLEW toward the target's
  float pos[3] = {0, 0, 0}, vel[3] = {0, 0, 0};
  float sp[3] = {0, 0, 0};  // the target as the policy sees it (leaned), which the module's envelope judges
  double t0 = 0;
  int last_outside = -1, controls = 0;  // control step index of the last sample outside the tolerance
  double hover_sum = 0, min_after = 1e9;
  int hover_n = 0;
  metrics::CommandSeries commands;
  std::vector<double> command_times;
};

EvalResult evaluate_deployed(const sim::RobotConfig& robot, const TaskConfig& task, const BatchPolicy& policy,
                             const EvalOptions& opt) {
  const int n = opt.starts;
  const Eigen::Vector3f target(0.f, 0.f, -4.f);  // NED: 4 m up, so starts up to 2 m below stay clear of the ground
  const float target_a[3] = {target.x(), target.y(), target.z()};
  const double hover_n_per_motor = sim::hover_thrust_per_motor(robot, sim::kStandardGravity);
  const float hover_speed = static_cast<float>(std::sqrt(hover_n_per_motor / sim::thrust_coefficient(robot.motors[0])));
  const neural_control::ThrustSpec spec{static_cast<float>(task.thrust_min), static_cast<float>(task.thrust_max)};
  const int M = static_cast<int>(robot.motors.size());
  std::vector<float> max_thrust(M), thr_fac(M);
  for (int j = 0; j < M; ++j) {
    max_thrust[j] = static_cast<float>(robot.motors[j].max_thrust);
    thr_fac[j] = static_cast<float>(robot.motors[j].thrust_curve_factor);
  }
  EvalResult r;
  r.per_start.resize(n);
  std::vector<DeployedStart> st(n);
  // The envelope's limits: the caller's, else the neural module's parameters at their defaults.
  core::Params default_params;
  if (!opt.envelope_params && default_params.add(neural_control::kParams) != core::ParamResult::Ok)
    throw std::logic_error("deployed eval: the neural module's parameters do not fit a parameter store");
  const core::Params& envelope_params = opt.envelope_params ? *opt.envelope_params : default_params;
  for (const auto& p : neural_control::kParams)
    if (envelope_params.find(p.name) < 0)
      throw std::invalid_argument(std::string("deployed eval: envelope parameters lack ") + p.name);
  // The takeoff point the envelope's floor is measured from: the ground under the target (NED z 0).
  constexpr float kHomeZ = 0.f;
  const float yaw_slew = envelope_params.get(envelope_params.find("NN_YAW_SLEW")) * static_cast<float>(M_PI / 180);
  // A start the envelope refuses as it stands (the vehicle hovering in the cascade's hands, switched to
  // the neural mode: its state, a hover command) is not one the firmware would let a policy fly: such
  // a start is drawn again. With --no-envelope every start is kept as drawn.
  const core::Airframe airframe = sitl::airframe_from_robot(robot);
  const float hover_thrust[neural_control::kActionSize] = {
      static_cast<float>(hover_n_per_motor), static_cast<float>(hover_n_per_motor),
      static_cast<float>(hover_n_per_motor), static_cast<float>(hover_n_per_motor)};
  auto refused = [&](const sim::VehicleStateT<float>& s) {
    neural_control::Envelope e;
    e.configure(envelope_params, airframe);
    e.reset(kHomeZ);
    const float q[4] = {s.attitude.w(), s.attitude.x(), s.attitude.y(), s.attitude.z()};
    const float p[3] = {s.position.x(), s.position.y(), s.position.z()};
    const float v[3] = {s.velocity.x(), s.velocity.y(), s.velocity.z()};
    const float w[3] = {s.angular_velocity.x(), s.angular_velocity.y(), s.angular_velocity.z()};
    return e.check_state(q, v, w, 0.f) != neural_control::Fault::kNone ||
           e.check_command(p, v, target_a, hover_thrust, 0.f) != neural_control::Fault::kNone;
  };
  const float hover_command = core::thrust_to_command(static_cast<float>(hover_n_per_motor), max_thrust[0], thr_fac[0]);
  for (int i = 0; i < n; ++i) {
    Rng rng(opt.seed, 0xE7A2ull, static_cast<std::uint64_t>(i));
    sim::VehicleStateT<float> s;
    for (int draw = 0;; ++draw) {
      s = sample_start(task, rng, hover_speed);
      for (int k = 0; k < 3; ++k) s.position[k] = target[k] + rng.uniform(-1.f, 1.f) * static_cast<float>(opt.position);
      Eigen::Vector3f dir;
      do {
        dir = {rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f)};
      } while (dir.squaredNorm() > 1.f || dir.squaredNorm() < 1e-4f);
      s.velocity = dir.normalized() * rng.uniform(0.f, static_cast<float>(opt.speed));
      if (!opt.envelope || !refused(s)) break;
      if (draw == 100)
        throw std::invalid_argument(task.source +
                                    ": deployed eval: the neural module's envelope refuses 100 starts in a row (are "
                                    "eval.position, eval.speed and the init ranges within the NN_* limits?)");
      ++r.starts_redrawn;
    }
    sitl::SitlOptions so;
    so.seed = opt.seed * 7919 + static_cast<std::uint64_t>(i);
    so.disturbances = false;
    so.estimator_only = true;
    auto& d = st[i];
    d.board = std::make_unique<sitl::Sitl>(robot, so);
    if (!opt.hover_thrust_estimate && d.board->params().set("HTE_TAU", 0.f) != core::ParamResult::Ok)
      throw std::logic_error("deployed eval: the estimator has no HTE_TAU");
    d.board->vehicle().reset(s);
    d.t0 = d.board->time();
    auto& t = d.board->topics();
    d.av.subscribe(t.vehicle_angular_velocity);
    d.att.subscribe(t.vehicle_attitude);
    d.lpos.subscribe(t.vehicle_local_position);
    // Until the estimator has a full state the motors hold the start's hover thrust.
    for (int j = 0; j < M; ++j) d.board->vehicle().set_command(j, hover_command);
    d.envelope.configure(envelope_params, d.board->airframe());
    d.envelope.reset(kHomeZ);
    auto& ps = r.per_start[i];
    ps.tilt_deg = tilt_deg_of(s.attitude);
    ps.yaw_error_deg = yaw_error_deg_of(s.attitude);
    ps.speed = s.velocity.norm();
    const Eigen::Vector3f to_target = (target - s.position).normalized();
    ps.closing_speed = s.velocity.dot(to_target);
    ps.distance = (target - s.position).norm();
  }
  const double dt = st.empty() ? 1.0 : st[0].board->vehicle().dt();
  const long physics_steps = std::lround(opt.duration_s / dt);
  ThreadPool pool(opt.threads > 0 ? opt.threads : ThreadPool::default_threads());
  std::vector<float> obs(static_cast<std::size_t>(n) * kObsSize), act(static_cast<std::size_t>(n) * kActSize);
  std::vector<int> ready_idx;
  std::vector<float> obs_ready, act_ready;
  double rate_hz = 0;
  for (long k = 0; k < physics_steps; ++k) {
    pool.for_range(n, [&](int, int b, int e) {
      for (int i = b; i < e; ++i) {
        auto& d = st[i];
        d.board->step();
        d.ready = false;
        if (d.board->vehicle().crashed()) d.crashed = true;
        msg::vehicle_angular_velocity_s av;
        if (!d.av.update(av)) continue;
        msg::vehicle_attitude_s att{};
        msg::vehicle_local_position_s lp{};
        d.att.copy(att);
        d.lpos.copy(lp);
        if (!att.timestamp || !lp.timestamp || !lp.xy_valid || !lp.z_valid) continue;
        const float pos[3] = {lp.x, lp.y, lp.z}, vel[3] = {lp.vx, lp.vy, lp.vz};
        // dt since the last step as the module takes it (0 on the first: the mode's entry).
        const uint64_t now = d.board->now_us();
        d.dt = d.controls ? static_cast<float>(now - d.last_step_us) * 1e-6f : 0.f;
        d.last_step_us = now;
        float* o = obs.data() + static_cast<std::size_t>(i) * kObsSize;
        float* sp = d.sp;
        std::copy_n(target_a, 3, sp);
        float q[4] = {att.q[0], att.q[1], att.q[2], att.q[3]};
        float w[3] = {av.xyz[0], av.xyz[1], av.xyz[2]};
        d.envelope.set_external_force(neural_control::apply_external_force(
            d.board->topics().external_force_estimate.latest(), now, static_cast<float>(robot.mass),
            static_cast<float>(opt.extf_k), static_cast<float>(opt.extf_tilt), d.dt, d.tilt_rate, sp, q, w));
        neural_control::build_observation(q, pos, vel, w, sp, o);
        // The module's heading (neural_control.cpp): from the heading at entry toward the target's (ENU yaw
        // 0) at NN_YAW_SLEW, the observation in that heading's frame; NN_YAW_SLEW 0: the target's at once.
        if (!d.controls) d.hold_yaw = neural_control::ned_heading(att.q);
        d.hold_yaw = neural_control::slew_heading(d.hold_yaw, kTargetHeadingNed, yaw_slew, d.dt);
        neural_control::rotate_observation_heading(o, neural_control::enu_yaw_of_ned_heading(d.hold_yaw));
        d.ready = true;
        // The envelope's state checks, before inference, on what the module reads (neural_control.cpp's
        // step): the attitude, the local position's velocity, the gyro sample.
        std::copy_n(pos, 3, d.pos);
        std::copy_n(vel, 3, d.vel);
        if (opt.envelope && d.fault == neural_control::Fault::kNone)
          d.fault = d.envelope.check_state(att.q, vel, av.xyz, d.dt);
      }
    });
    ready_idx.clear();
    for (int i = 0; i < n; ++i)
      if (st[i].ready) ready_idx.push_back(i);
    if (ready_idx.empty()) continue;
    const int m = static_cast<int>(ready_idx.size());
    obs_ready.resize(static_cast<std::size_t>(m) * kObsSize);
    act_ready.resize(static_cast<std::size_t>(m) * kActSize);
    for (int c = 0; c < m; ++c)
      std::copy_n(obs.data() + static_cast<std::size_t>(ready_idx[c]) * kObsSize, kObsSize,
                  obs_ready.data() + static_cast<std::size_t>(c) * kObsSize);
    policy(obs_ready.data(), m, act_ready.data());
    for (int c = 0; c < m; ++c) {
      const int i = ready_idx[c];
      auto& d = st[i];
      const float* a = act_ready.data() + static_cast<std::size_t>(c) * kActSize;
      std::vector<float> u(static_cast<std::size_t>(M));
      float thrust[neural_control::kActionSize] = {};
      bool finite = true;
      // The module's command: the policy's newtons scaled by the board estimator's hover thrust estimate,
      // published as the module publishes it: the board applies it to the motors at its next step, and
      // the estimator sees the commands it measures against (neural_control.cpp).
      auto& topics = d.board->topics();
      const float scale = neural_control::thrust_scale_of_ratio(topics.hover_thrust_estimate.latest().thrust_ratio);
      msg::actuator_motors_s out{};
      out.timestamp = d.board->now_us();
      for (int j = 0; j < msg::actuator_motors_s::kMaxMotors; ++j) out.control[j] = NAN;
      for (int j = 0; j < M; ++j) {
        const float th = neural_control::action_to_thrust(a[j], spec);
        if (j < neural_control::kActionSize) thrust[j] = th;
        finite = finite && std::isfinite(a[j]);
        u[j] = core::thrust_to_command(th * scale, max_thrust[j], thr_fac[j]);
        if (j < msg::actuator_motors_s::kMaxMotors) out.control[j] = u[j];
      }
      topics.actuator_motors.publish(out);
      const double t = d.board->time() - d.t0;
      // The envelope's command checks, after inference (the module's order: a non-finite output first),
      // unless a state check of this step faulted already; the first fault is recorded, at this step.
      if (opt.envelope && d.fault == neural_control::Fault::kNone)
        d.fault = !finite ? neural_control::Fault::kNonFiniteOutput
                          : d.envelope.check_command(d.pos, d.vel, d.sp, thrust, d.dt);
      if (d.fault != neural_control::Fault::kNone && r.per_start[i].envelope_fault == 0) {
        r.per_start[i].envelope_fault = static_cast<int>(d.fault);
        r.per_start[i].envelope_fault_s = t;
        r.per_start[i].envelope_fault_step = d.controls;
      }
      if (i == opt.trace_start) {
        std::array<float, 20> row{};
        row[0] = static_cast<float>(t);
        for (int q = 0; q < kObsSize; ++q) row[1 + q] = obs_ready[static_cast<std::size_t>(c) * kObsSize + q];
        for (int q = 0; q < kActSize; ++q) row[16 + q] = a[q];
        r.trace.push_back(row);
      }
      if (opt.observations_every > 0 && d.controls % opt.observations_every == 0) {
        std::array<float, 15> o;
        std::copy_n(obs_ready.data() + static_cast<std::size_t>(c) * kObsSize, kObsSize, o.begin());
        r.observations.push_back(o);
      }
      d.commands.push_back(std::move(u));
      d.command_times.push_back(t);
      // Scores from the true state at this control step.
      const auto x = d.board->vehicle().state();
      const double dist = (x.position - target).norm();
      if (!(dist < task.crash_distance)) d.crashed = true;
      if (!(dist <= opt.tolerance)) d.last_outside = d.controls;
      if (t >= opt.duration_s - 1.0) d.hover_sum += dist, ++d.hover_n;
      if (t >= opt.reach_s) d.min_after = std::min(d.min_after, dist);
      auto& mt = r.per_start[i].max_tilt_deg;
      mt = std::max(mt, tilt_deg_of(x.attitude));
      ++d.controls;
    }
  }
  r.starts = n;
  r.time_to_reach.resize(n);
  double reach_sum = 0;
  std::vector<metrics::ActuationQuality> qs;
  for (int i = 0; i < n; ++i) {
    auto& d = st[i];
    const auto& ct = d.command_times;
    if (ct.size() > 1) rate_hz = static_cast<double>(ct.size() - 1) / (ct.back() - ct.front());
    // Reached when the sample after the last one outside the tolerance was taken.
    double reach = -1;
    if (d.last_outside < 0 && !ct.empty())
      reach = ct.front();
    else if (d.last_outside + 1 < static_cast<int>(ct.size()))
      reach = ct[static_cast<std::size_t>(d.last_outside) + 1];
    r.time_to_reach[i] = d.crashed ? -1.0 : reach;
    const double hover = d.hover_n ? d.hover_sum / d.hover_n : 0;
    auto& ps = r.per_start[i];
    ps.hover_error = hover;
    ps.min_distance_after_reach_s = d.min_after;
    ps.crashed = d.crashed;
    metrics::Window hold{ct.size(), ct.size()};
    for (std::size_t q = 0; q < ct.size(); ++q)
      if (ct[q] >= opt.duration_s - opt.hold_s) {
        hold.first = q;
        break;
      }
    ps.actuation = metrics::actuation_quality(d.commands, rate_hz, {hold}, {}, opt.spectral_smoothness);
    // The largest one-step change also counts the step from the hover command before the start to the
    // policy's first (in flight: the cascade's last command, or the policy's own before a setpoint jump).
    if (!d.commands.empty())
      for (const float u : d.commands.front())
        ps.actuation.max_abs_change =
            std::max(ps.actuation.max_abs_change, std::abs(static_cast<double>(u) - hover_command));
    if (ps.envelope_fault) ++r.envelope_trips;  // crashed or not
    if (d.crashed) {
      ++r.crashes;
      continue;
    }
    qs.push_back(ps.actuation);
    r.hover_error_mean += hover;
    r.hover_error_max = std::max(r.hover_error_max, hover);
    if (reach >= 0 && !ps.envelope_fault && reach <= opt.reach_s + 1e-9) {
      ++r.successes;
      reach_sum += reach;
      r.time_to_reach_max = std::max(r.time_to_reach_max, reach);
    }
  }
  finish_totals(r, reach_sum, rate_hz, qs);
  return r;
}

}  // namespace

EvalResult evaluate_position(const sim::RobotConfig& robot, const TaskConfig& task, const BatchPolicy& policy,
                             const EvalOptions& opt) {
  return opt.deployed ? evaluate_deployed(robot, task, policy, opt) : evaluate_ideal(robot, task, policy, opt);
}

namespace {

EvalResult evaluate_ideal(const sim::RobotConfig& robot, const TaskConfig& task, const BatchPolicy& policy,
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
    ps.tilt_deg = tilt_deg_of(s.attitude);
    ps.yaw_error_deg = yaw_error_deg_of(s.attitude);
    ps.speed = s.velocity.norm();
    ps.closing_speed = -s.velocity.dot(dir.normalized());
    ps.distance = s.position.norm();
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
  std::vector<metrics::CommandSeries> commands(n);
  const int reach_step = static_cast<int>(std::lround(opt.reach_s * opt.rate_hz)) - 1;
  const float target[3] = {0, 0, 0};
  auto observe_all = [&] {
    for (int i = 0; i < n; ++i) {
      float p[3], v[3], q[4], w[3];
      batch_state(batch, i, p, v, q, w);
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
    for (std::size_t k = 0; k < act.size(); ++k) thrust[k] = core::action_to_thrust(act[k], tmin, tmax);
    for (int i = 0; i < n; ++i) {
      std::vector<float> u(kActSize);
      for (int j = 0; j < kActSize; ++j)
        u[j] = core::thrust_to_command(thrust[static_cast<std::size_t>(i) * kActSize + j],
                                       static_cast<float>(robot.motors[j].max_thrust),
                                       static_cast<float>(robot.motors[j].thrust_curve_factor));
      commands[i].push_back(std::move(u));
    }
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
    const std::size_t hold = static_cast<std::size_t>(std::lround(opt.hold_s * opt.rate_hz));
    const std::size_t len = commands[i].size();
    r.per_start[i].actuation = metrics::actuation_quality(
        commands[i], opt.rate_hz, {{len > hold ? len - hold : 0, len}}, {}, opt.spectral_smoothness);
    if (crashed[i]) ++r.crashes;
    if (!crashed[i] && reach >= 0 && reach <= opt.reach_s + 1e-9) {
      ++r.successes;
      reach_sum += reach;
      r.time_to_reach_max = std::max(r.time_to_reach_max, reach);
    }
  }
  std::vector<metrics::ActuationQuality> qs;
  for (int i = 0; i < n; ++i)
    if (!crashed[i]) qs.push_back(r.per_start[i].actuation);
  finish_totals(r, reach_sum, opt.rate_hz, qs);
  return r;
}

}  // namespace
}  // namespace nnfc::learn
