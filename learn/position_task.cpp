#include "learn/position_task.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "firmware/core/thrust_curve.h"
#include "firmware/modules/neural_control/observation.h"
#include "firmware/modules/neural_control/neural_control_params.h"
#include "sim/motor_model.h"
#include "sitl/sitl.h"

namespace nnfc::learn {

// The flight side's own builder (header-only, freestanding): training and flight cannot drift apart.
void make_observation(const float target_ned[3], const float p[3], const float v[3], const float q[4], const float w[3],
                      float obs[kObsSize]) {
  static_assert(kObsSize == neural_control::kObservationSize);
  neural_control::build_observation(q, p, v, w, target_ned, obs);
}

void tighten_envelope(core::Params& p, const TaskConfig::EnvelopeMargin& m) {
  // f(value) for the parameter `name` where its margin is under 1.
  auto tighten = [&](const char* name, double margin, auto f) {
    if (margin >= 1) return;
    const int i = p.find(name);
    if (i < 0 || p.set(i, f(p.get(i), static_cast<float>(margin))) != core::ParamResult::Ok)
      throw std::logic_error(std::string("position task: cannot tighten ") + name);
  };
  const auto times = [](float v, float k) { return v * k; };
  tighten("NN_MAX_TILT", m.tilt, times);
  tighten("NN_MAX_RATE", m.rates, times);
  tighten("NN_MAX_YAW_RATE", m.rates, times);
  tighten("NN_MAX_SPEED", m.speed, times);
  tighten("NN_MAX_POS_ERR", m.position, times);
  tighten("NN_THR_MIN", m.thrust, [](float v, float k) { return 1.f - (1.f - v) * k; });
  tighten("NN_THR_MAX", m.thrust, [](float v, float k) { return 1.f + (v - 1.f) * k; });
}

RewardTerms reward_terms(const RewardConfig& r, const float o[kObsSize], const float a[kActSize],
                         const float ap[kActSize], float dt_scale) {
  RewardTerms t;
  const float d = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
  t.position = static_cast<float>(r.pos_far_weight * std::exp(-d / r.pos_far_scale) +
                                  r.pos_near_weight * std::exp(-d / r.pos_near_scale) - r.pos_linear_weight * d +
                                  (d < r.pos_arrive_radius ? r.pos_arrive_weight : 0.0));
  // Rotation angle to identity (level, yaw 0): trace R = 1 + 2 cos(angle). The third row follows from the
  // first two: R22 = R00 R11 - R01 R10.
  const float r22 = o[3 + 0] * o[3 + 4] - o[3 + 1] * o[3 + 3];
  const float one_minus_cos = 1.f - 0.5f * (o[3] + o[7] + r22 - 1.f);
  t.orientation = static_cast<float>(r.ori_weight * std::exp(-one_minus_cos / r.ori_scale));
  // Tilt: cos = R22. Heading: body x projected on the horizontal plane (R00, R10); pointing straight up or
  // down it has no heading, and counts as the worst.
  const float h = std::sqrt(o[3] * o[3] + o[6] * o[6]);
  const float cos_yaw = h > 1e-6f ? o[3] / h : -1.f;
  t.orientation += static_cast<float>(r.tilt_weight * std::exp(-(1.f - r22) / r.tilt_scale) +
                                      r.yaw_weight * std::exp(-(1.f - cos_yaw) / r.yaw_scale) -
                                      r.yaw_linear_weight * std::acos(std::clamp(cos_yaw, -1.f, 1.f)));
  // Penalties saturate (w (1 - exp(-x))): bounded below, so ending an episode early never pays.
  auto sat = [](double w, float x) { return static_cast<float>(w * (1.0 - std::exp(-static_cast<double>(x)))); };
  t.lin_vel = sat(r.lin_vel_weight, o[9] * o[9] + o[10] * o[10] + o[11] * o[11]);
  t.ang_vel = sat(r.ang_vel_weight, o[12] * o[12] + o[13] * o[13] + o[14] * o[14]);
  float aa = 0, da = 0, jump = 0;
  const float limit = static_cast<float>(r.action_jump_limit);
  for (int j = 0; j < kActSize; ++j) {
    aa += a[j] * a[j];
    da += (a[j] - ap[j]) * (a[j] - ap[j]);
    const float beyond = std::abs(a[j] - ap[j]) - limit;
    if (beyond > 0.f) jump += beyond * beyond;
  }
  t.action = sat(r.action_weight, aa);
  t.action_rate = sat(r.action_rate_weight, da);
  t.action_jump = static_cast<float>(r.action_jump_weight) * jump;
  t.position *= dt_scale;
  t.orientation *= dt_scale;
  t.lin_vel *= dt_scale;
  t.ang_vel *= dt_scale;
  t.action *= dt_scale;
  t.action_rate *= dt_scale;
  t.action_jump *= dt_scale;
  return t;
}

void batch_state(const sim::Batch& batch, int i, float p[3], float v[3], float q[4], float w[3]) {
  using F = sim::Batch::Field;
  auto at = [&](F f) { return batch.field(f)[i]; };
  p[0] = at(F::kPx), p[1] = at(F::kPy), p[2] = at(F::kPz);
  v[0] = at(F::kVx), v[1] = at(F::kVy), v[2] = at(F::kVz);
  q[0] = at(F::kQw), q[1] = at(F::kQx), q[2] = at(F::kQy), q[3] = at(F::kQz);
  w[0] = at(F::kWx), w[1] = at(F::kWy), w[2] = at(F::kWz);
}

sim::VehicleStateT<float> sample_start(const TaskConfig& task, Rng& rng, float hover_rotor_speed) {
  sim::VehicleStateT<float> s;
  const auto& in = task.init;
  const float deg = 3.14159265358979f / 180.f;
  for (int k = 0; k < 3; ++k) {
    s.position[k] = rng.uniform(-1.f, 1.f) * static_cast<float>(in.position);
    s.velocity[k] = rng.uniform(-1.f, 1.f) * static_cast<float>(in.velocity);
    s.angular_velocity[k] = rng.uniform(-1.f, 1.f) * static_cast<float>(in.rates);
  }
  const float roll = rng.uniform(-1.f, 1.f) * static_cast<float>(in.roll_pitch_deg) * deg;
  const float pitch = rng.uniform(-1.f, 1.f) * static_cast<float>(in.roll_pitch_deg) * deg;
  const float yaw = rng.uniform(-1.f, 1.f) * static_cast<float>(in.yaw_deg) * deg;
  s.attitude = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()) * Eigen::AngleAxisf(pitch, Eigen::Vector3f::UnitY()) *
               Eigen::AngleAxisf(roll, Eigen::Vector3f::UnitX());
  s.rotor_speed.fill(hover_rotor_speed);
  return s;
}

PositionEnv::PositionEnv(const sim::RobotConfig& robot, const TaskConfig& task, int num_envs, std::uint64_t seed,
                         int threads)
    : robot_(robot),
      task_(task),
      n_(num_envs),
      seed_(seed),
      pool_(threads > 0 ? threads : ThreadPool::default_threads()) {
  if (static_cast<int>(robot.motors.size()) != kActSize)
    throw std::invalid_argument(robot.source + ": the position task needs a 4-motor vehicle, this one has " +
                                std::to_string(robot.motors.size()));
  if (task.randomization.wind_force_std >= 0) robot_.disturbance.force_std = task.randomization.wind_force_std;
  sim::SimOptions opt;
  opt.dt = 1.0 / (task.policy_rate_hz * task.sim_substeps);
  opt.ground = false;  // the task flies in free space around the target
  opt.seed = seed;
  batch_ = std::make_unique<sim::Batch>(robot_, n_, opt, 1, 0);
  const double hover_n = sim::hover_thrust_per_motor(robot_, opt.gravity);
  hover_speed_ = static_cast<float>(std::sqrt(hover_n / sim::thrust_coefficient(robot_.motors[0])));
  rng_.resize(n_);
  prev_action_.assign(static_cast<std::size_t>(n_) * kActSize, 0.f);
  cur_action_.assign(static_cast<std::size_t>(n_) * kActSize, 0.f);
  thrust_.assign(static_cast<std::size_t>(n_) * kActSize, 0.f);
  noise_scale_.assign(n_, 1.f);
  steps_.assign(n_, 0);
  latency_.assign(n_, 0);
  obs_latency_.assign(n_, 0);
  history_len_ = task.randomization.obs_latency_max_steps + 1;
  history_.assign(static_cast<std::size_t>(n_) * history_len_ * 6, 0.f);
  episode_index_.assign(n_, 0);
  hold_heading_.assign(n_, 0.f);
  if (task.extf_k > 0 || task.extf_tilt > 0) force_est_.assign(3 * static_cast<std::size_t>(n_), 0.f);
  if (task.extf_tilt > 0) tilt_rate_.assign(static_cast<std::size_t>(n_), {});
  judged_.assign(n_, 0);
  tripped_.assign(n_, 0);
  if (task.envelope_termination) {
    core::Params params;
    if (params.add(neural_control::kParams) != core::ParamResult::Ok)
      throw std::logic_error("position task: the neural module's parameters do not fit a parameter store");
    tighten_envelope(params, task.envelope_margin);
    const core::Airframe airframe = sitl::airframe_from_robot(robot_);
    envelope_.resize(n_);
    for (auto& e : envelope_) e.configure(params, airframe);
  }
  max_steps_ = static_cast<int>(std::lround(task.episode_s * task.policy_rate_hz));
}

PositionEnv::~PositionEnv() = default;

void PositionEnv::start_episode(int i) {
  Rng& rng = rng_[i];
  batch_->reset(i, sample_start(task_, rng, hover_speed_));
  const auto& dr = task_.randomization;
  sim::ScaleRanges ranges{dr.mass, dr.inertia, dr.thrust_coefficient, dr.motor_time_constant};
  batch_->set_scales(
      i, sim::sample_scales(ranges, seed_ ^ 0xD0A1ull, static_cast<std::uint64_t>(i) * 1000003ull + episode_index_[i]));
  noise_scale_[i] = rng.uniform(static_cast<float>(dr.obs_noise_scale_min), static_cast<float>(dr.obs_noise_scale_max));
  latency_[i] = static_cast<int>(rng.below(static_cast<std::uint64_t>(dr.latency_max_substeps) + 1));
  obs_latency_[i] =
      dr.obs_latency_min_steps +
      static_cast<int>(rng.below(static_cast<std::uint64_t>(dr.obs_latency_max_steps - dr.obs_latency_min_steps) + 1));
  // The estimate before the start: as if the vehicle had been where it starts all along.
  for (int h = 0; h < history_len_; ++h) push_history(i);
  {
    float p[3], v[3], q[4], w[3];
    batch_state(*batch_, i, p, v, q, w);
    hold_heading_[i] = neural_control::ned_heading(q);
  }
  if (!envelope_.empty()) envelope_[i].reset(NAN);  // free space: no floor
  if (!force_est_.empty()) std::fill_n(force_est_.begin() + 3 * static_cast<std::ptrdiff_t>(i), 3, 0.f);
  if (!tilt_rate_.empty()) tilt_rate_[static_cast<std::size_t>(i)] = {};
  judged_[i] = 0;
  tripped_[i] = 0;
  steps_[i] = 0;
  ++episode_index_[i];
  // Actions start at the hover thrust, so the first action-rate penalty is relative to hover.
  const float hover_a = 2.f *
                            (static_cast<float>(sim::hover_thrust_per_motor(robot_, batch_->options().gravity)) -
                             static_cast<float>(task_.thrust_min)) /
                            static_cast<float>(task_.thrust_max - task_.thrust_min) -
                        1.f;
  for (int j = 0; j < kActSize; ++j) {
    prev_action_[static_cast<std::size_t>(i) * kActSize + j] = hover_a;
    cur_action_[static_cast<std::size_t>(i) * kActSize + j] = hover_a;
  }
}

void PositionEnv::push_history(int i) {
  using F = sim::Batch::Field;
  float* h = history_.data() + static_cast<std::size_t>(i) * history_len_ * 6;
  for (int k = history_len_ - 1; k > 0; --k)
    for (int j = 0; j < 6; ++j) h[k * 6 + j] = h[(k - 1) * 6 + j];
  const F f[6] = {F::kPx, F::kPy, F::kPz, F::kVx, F::kVy, F::kVz};
  for (int j = 0; j < 6; ++j) h[j] = batch_->field(f[j])[i];
}

void PositionEnv::hold_frame(int i, float* o) const {
  if (task_.heading_slew_deg_s > 0)
    neural_control::rotate_observation_heading(o, neural_control::enu_yaw_of_ned_heading(hold_heading_[i]));
}

// The module's order: the state checks on the state the policy saw, then the command it gave (the
// thrusts about to be applied), both on the true state and the target at the origin.
void PositionEnv::judge_envelope(int i, float dt) {
  float p[3], v[3], q[4], w[3];
  batch_state(*batch_, i, p, v, q, w);
  const float target[3] = {0, 0, 0};
  neural_control::Fault f = envelope_[i].check_state(q, v, w, dt);
  if (f == neural_control::Fault::kNone)
    f = envelope_[i].check_command(p, v, target, thrust_.data() + static_cast<std::size_t>(i) * kActSize, dt);
  if (f != neural_control::Fault::kNone && judged_[i]) tripped_[i] = 1;
  judged_[i] = 1;
}

void PositionEnv::update_force_estimate(int i, float dt) {
  float p[3], v[3], q[4], w[3];
  batch_state(*batch_, i, p, v, q, w);
  const auto fb = batch_->specific_force_body(i);
  float t = 0;
  for (int j = 0; j < kActSize; ++j) t += thrust_[static_cast<std::size_t>(i) * kActSize + j];
  const float m = static_cast<float>(robot_.mass);
  const core::Vec3 body{m * static_cast<float>(fb.x()), m * static_cast<float>(fb.y()),
                        m * static_cast<float>(fb.z()) + t};
  const core::Vec3 f = core::Quat{q[0], q[1], q[2], q[3]}.rotate(body);
  const float a = dt / (static_cast<float>(task_.extf_tau_s) + dt);
  float* e = force_est_.data() + 3 * static_cast<std::size_t>(i);
  e[0] += a * (f.x - e[0]);
  e[1] += a * (f.y - e[1]);
  e[2] += a * (f.z - e[2]);
}

void PositionEnv::tilt_force(int i, float h[3]) const {
  const float lean = task_.extf_with_wind_ramp ? wind_ramp_ : 1.f;
  neural_control::tilt_force(h, force_est_.data() + 3 * static_cast<std::size_t>(i),
                             static_cast<float>(robot_.mass) * core::kGravity,
                             static_cast<float>(task_.extf_tilt) * lean);
}

void PositionEnv::update_tilt_rate(int i, float dt) {
  float h[3];
  tilt_force(i, h);
  neural_control::update_tilt_rate(tilt_rate_[static_cast<std::size_t>(i)], h, dt);
}

void PositionEnv::observe(int i, float* obs, bool noisy) {
  float target[3] = {0, 0, 0};
  // Position and velocity as the (late) estimate has them; attitude and rates are current (the gyro).
  float p_now[3], v_now[3], q[4], w[3];
  batch_state(*batch_, i, p_now, v_now, q, w);
  const float* h = history_.data() + (static_cast<std::size_t>(i) * history_len_ + obs_latency_[i]) * 6;
  const float p[3] = {h[0], h[1], h[2]};
  const float v[3] = {h[3], h[4], h[5]};
  // The neural module's lean (NN_EXTF_K) and tilt (NN_EXTF_TILT), on the last step's estimate.
  const float lean = task_.extf_with_wind_ramp ? wind_ramp_ : 1.f;
  if (!force_est_.empty() && lean > 0.f) {
    const float* force = force_est_.data() + 3 * static_cast<std::size_t>(i);
    const float m = static_cast<float>(robot_.mass);
    if (task_.extf_k > 0) neural_control::lean_setpoint(target, force, m, static_cast<float>(task_.extf_k) / lean);
    if (task_.extf_tilt > 0) {
      // As the module: the rates relative to the tilt's turn, then the attitude tilted into this step's h
      // (update_tilt_rate's, from the same estimate; at an episode's start, before any, the zero estimate's).
      const neural_control::TiltRate& tr = tilt_rate_[static_cast<std::size_t>(i)];
      float ht[3];
      if (tr.primed)
        for (int k = 0; k < 3; ++k) ht[k] = tr.h[k];
      else
        tilt_force(i, ht);
      neural_control::relative_rates(tr, q, w);
      neural_control::tilt_attitude_holding(q, ht);
    }
  }
  float* o = obs + static_cast<std::size_t>(i) * kObsSize;
  if (!noisy) {
    make_observation(target, p, v, q, w, o);
    hold_frame(i, o);
    return;
  }
  Rng& rng = rng_[i];
  const float k = noise_scale_[i];
  // Small random rotation (Euler-angle noise) applied in the body frame.
  const float ex = k * rng.normal(0.f, static_cast<float>(task_.noise.euler));
  const float ey = k * rng.normal(0.f, static_cast<float>(task_.noise.euler));
  const float ez = k * rng.normal(0.f, static_cast<float>(task_.noise.euler));
  Eigen::Quaternionf qn(q[0], q[1], q[2], q[3]);
  qn = qn * Eigen::Quaternionf(1.f, 0.5f * ex, 0.5f * ey, 0.5f * ez).normalized();
  q[0] = qn.w();
  q[1] = qn.x();
  q[2] = qn.y();
  q[3] = qn.z();
  make_observation(target, p, v, q, w, o);
  for (int j = 0; j < 3; ++j) o[j] += k * rng.normal(0.f, static_cast<float>(task_.noise.position));
  for (int j = 9; j < 12; ++j) o[j] += k * rng.normal(0.f, static_cast<float>(task_.noise.velocity));
  for (int j = 12; j < 15; ++j) o[j] += k * rng.normal(0.f, static_cast<float>(task_.noise.rates));
  hold_frame(i, o);
}

void PositionEnv::reset(std::uint64_t seed, float* obs) {
  seed_ = seed;
  for (int i = 0; i < n_; ++i) {
    rng_[i] = Rng(seed, 0xE5Full, static_cast<std::uint64_t>(i));
    episode_index_[i] = 0;
    start_episode(i);
    // Stagger episode clocks so timeouts don't arrive all at once.
    steps_[i] = static_cast<int>(rng_[i].below(static_cast<std::uint64_t>(max_steps_)));
    observe(i, obs, true);
  }
}

void PositionEnv::step(const float* actions, float* obs, float* reward, std::uint8_t* done, std::uint8_t* timeout) {
  const float tmin = static_cast<float>(task_.thrust_min), tmax = static_cast<float>(task_.thrust_max);
  const int S = task_.sim_substeps;
  const float dt_scale = static_cast<float>(1.0 / (task_.policy_rate_hz * 0.01));
  const float slew = static_cast<float>(task_.heading_slew_deg_s * 3.14159265358979 / 180);
  const float policy_dt = static_cast<float>(1.0 / task_.policy_rate_hz);
  // Actions: clip, keep the previous one for the latency substeps.
  for (int i = 0; i < n_ * kActSize; ++i) {
    prev_action_[i] = cur_action_[i];
    const float a = actions[i];
    cur_action_[i] = a < -1.f ? -1.f : (a > 1.f ? 1.f : a);
  }
  if (!envelope_.empty()) {
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < kActSize; ++j)
        thrust_[static_cast<std::size_t>(i) * kActSize + j] =
            core::action_to_thrust(cur_action_[static_cast<std::size_t>(i) * kActSize + j], tmin, tmax);
    pool_.run(pool_.size(), [&](int p) {
      int b, e;
      split_range(n_, pool_.size(), p, b, e);
      for (int i = b; i < e; ++i) judge_envelope(i, policy_dt);
    });
  }
  const auto& dr = task_.randomization;
  if (dr.wind_ramp_end_steps > 0 && dr.wind_force_std > 0) {
    const double x = dr.wind_ramp_end_steps > dr.wind_ramp_start_steps
                         ? (static_cast<double>(env_steps_) - dr.wind_ramp_start_steps) /
                               (dr.wind_ramp_end_steps - dr.wind_ramp_start_steps)
                         : (env_steps_ >= dr.wind_ramp_end_steps ? 1.0 : 0.0);
    const double share = std::clamp(x, 0.0, 1.0);
    wind_ramp_ = static_cast<float>(share);
    batch_->set_force_disturbance_std(dr.wind_force_std * share);  // in double, as x500_ppo was trained
  }
  env_steps_ += n_;
  const auto t0 = std::chrono::steady_clock::now();
  const int blocks = batch_->block_count();
  for (int s = 0; s < S; ++s) {
    for (int i = 0; i < n_; ++i) {
      const float* a =
          (s < latency_[i] ? prev_action_.data() : cur_action_.data()) + static_cast<std::size_t>(i) * kActSize;
      for (int j = 0; j < kActSize; ++j)
        thrust_[static_cast<std::size_t>(i) * kActSize + j] = core::action_to_thrust(a[j], tmin, tmax);
    }
    batch_->set_thrusts(thrust_);
    pool_.run(pool_.size(), [&](int p) {
      int b, e;
      split_range(blocks, pool_.size(), p, b, e);
      if (b < e) batch_->step_blocks(b, e);
    });
  }
  sim_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const float crash2 = static_cast<float>(task_.crash_distance * task_.crash_distance);
  const float cos_crash_tilt =
      task_.crash_tilt_deg >= 180 ? -2.f : static_cast<float>(std::cos(task_.crash_tilt_deg * 3.14159265358979 / 180));
  const int parts = pool_.size();
  std::vector<long> fin(parts, 0), cr(parts, 0), near(parts, 0), trips(parts, 0);
  std::vector<double> fd(parts, 0.0);
  pool_.run(parts, [&](int p) {
    int b, e;
    split_range(n_, parts, p, b, e);
    for (int i = b; i < e; ++i) {
      float o[kObsSize];
      // Noise-free observation for the reward and termination.
      const float target[3] = {0, 0, 0};
      float pp[3], vv[3], qq[4], ww[3];
      batch_state(*batch_, i, pp, vv, qq, ww);
      make_observation(target, pp, vv, qq, ww, o);
      if (slew > 0)
        hold_heading_[i] = neural_control::slew_heading(hold_heading_[i], kTargetHeadingNed, slew, policy_dt);
      hold_frame(i, o);
      const std::size_t ai = static_cast<std::size_t>(i) * kActSize;
      RewardTerms t = reward_terms(task_.reward, o, cur_action_.data() + ai, prev_action_.data() + ai, dt_scale);
      float r = t.total();
      const float d2 = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
      const float r22 = o[3] * o[7] - o[4] * o[6];                                   // cos(tilt)
      const bool crash = !(d2 < crash2) || !(r22 >= cos_crash_tilt) || tripped_[i];  // also catches NaN
      ++steps_[i];
      const bool tout = !crash && steps_[i] >= max_steps_;
      if (crash) r -= static_cast<float>(task_.reward.crash_penalty);
      reward[i] = r;
      done[i] = crash || tout;
      timeout[i] = tout;
      if (done[i]) {
        ++fin[p];
        if (crash) ++cr[p];
        if (tripped_[i]) ++trips[p];
        const float d = std::sqrt(d2);
        if (!crash) {
          fd[p] += d;
          if (d < task_.eval_tolerance) ++near[p];
        }
        start_episode(i);
      } else {
        push_history(i);
        if (!force_est_.empty()) update_force_estimate(i, policy_dt);
        if (!tilt_rate_.empty()) update_tilt_rate(i, policy_dt);
      }
      observe(i, obs, true);
    }
  });
  for (int p = 0; p < parts; ++p) {
    finished_ += fin[p];
    crashed_ += cr[p];
    final_dist_sum_ += fd[p];
    near_count_ += near[p];
    envelope_trips_ += trips[p];
  }
}

std::vector<std::pair<std::string, double>> PositionEnv::take_episode_stats() {
  std::vector<std::pair<std::string, double>> s;
  if (finished_ > 0) {
    const long ok = finished_ - crashed_;
    s.push_back({"crash_rate", static_cast<double>(crashed_) / finished_});
    s.push_back({"final_dist", ok ? final_dist_sum_ / ok : 0.0});
    s.push_back({"success", static_cast<double>(near_count_) / finished_});
    if (!envelope_.empty()) s.push_back({"envelope_trip_rate", static_cast<double>(envelope_trips_) / finished_});
  }
  finished_ = crashed_ = near_count_ = envelope_trips_ = 0;
  final_dist_sum_ = 0;
  return s;
}

}  // namespace nnfc::learn
