// The position task: observation frames against CONVENTIONS' PX4 formula, hand-computed observation
// and reward cases, action mapping, termination, config errors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "learn/position_task.h"
#include "learn/task_config.h"
#include "modules/neural_control/neural_control_params.h"
#include "sim/robot_config.h"

using namespace nnfc::learn;

namespace {
std::string robot_path() { return std::string(NNFC_SOURCE_DIR) + "/configs/robots/x500.yaml"; }
}  // namespace

TEST(Observation, RotationMatchesPx4FormulaOnRandomAttitudes) {
  // PX4: R_ENU<-FLU = F P R_NED<-FRD F^T, v_ENU = F P v_NED (CONVENTIONS.md).
  Eigen::Matrix3d F = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Matrix3d P;
  P << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0, 1);
  for (int k = 0; k < 200; ++k) {
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    q.normalize();
    const Eigen::Matrix3d R_enu = F * P * q.toRotationMatrix() * F.transpose();
    const Eigen::Vector3d p(n(rng), n(rng), n(rng)), v(n(rng), n(rng), n(rng)), w(n(rng), n(rng), n(rng)),
        tgt(n(rng), n(rng), n(rng));
    const float pf[3] = {float(p.x()), float(p.y()), float(p.z())}, vf[3] = {float(v.x()), float(v.y()), float(v.z())};
    const float wf[3] = {float(w.x()), float(w.y()), float(w.z())},
                tf[3] = {float(tgt.x()), float(tgt.y()), float(tgt.z())};
    const float qf[4] = {float(q.w()), float(q.x()), float(q.y()), float(q.z())};
    float o[kObsSize];
    make_observation(tf, pf, vf, qf, wf, o);
    const Eigen::Vector3d e_enu = F * P * (tgt - p), v_enu = F * P * v, w_flu = F * w;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(o[i], e_enu[i], 1e-5);
      EXPECT_NEAR(o[3 + i], R_enu(0, i), 1e-5);
      EXPECT_NEAR(o[6 + i], R_enu(1, i), 1e-5);
      EXPECT_NEAR(o[9 + i], v_enu[i], 1e-5);
      EXPECT_NEAR(o[12 + i], w_flu[i], 1e-5);
    }
  }
}

TEST(Observation, HandComputedCase) {
  // Level, nose north: in ENU/FLU the body x axis points along world +y (R row 0 = (0,-1,0), row 1 = (1,0,0)).
  const float target[3] = {0, 0, -1};
  const float p[3] = {1, 2, 3}, v[3] = {0.5f, -1, 2}, q[4] = {1, 0, 0, 0}, w[3] = {0.1f, 0.2f, 0.3f};
  float o[kObsSize];
  make_observation(target, p, v, q, w, o);
  // error NED = (-1, -2, -4) -> ENU (-2, -1, 4)
  const float expect[kObsSize] = {-2, -1, 4, 0, -1, 0, 1, 0, 0, -1, 0.5f, -2, 0.1f, -0.2f, -0.3f};
  for (int i = 0; i < kObsSize; ++i) EXPECT_NEAR(o[i], expect[i], 1e-6f) << i;
}

TEST(Reward, HandComputedTerms) {
  RewardConfig r;  // defaults: far 1 / 1 m, near 2 / 0.1 m, ori 0.5 / 0.2, v 0.02, w 0.05, a 0.05, da 0.2
  // Level with yaw 0 in ENU (R = I): rows (1,0,0), (0,1,0).
  const float o[kObsSize] = {0.3f, 0.4f, 0.f, 1, 0, 0, 0, 1, 0, 1, 2, 2, 0.f, 0.3f, 0.4f};
  const float a[4] = {0.5f, 0, 0, 0}, ap[4] = {0.f, 0, 0, 0.5f};
  RewardTerms t = reward_terms(r, o, a, ap, 1.f);
  EXPECT_NEAR(t.position, std::exp(-0.5) + 2 * std::exp(-5.0), 1e-6);
  EXPECT_NEAR(t.orientation, 0.5, 1e-6);
  // Saturating penalties w (1 - exp(-x)).
  EXPECT_NEAR(t.lin_vel, 0.02 * (1 - std::exp(-9.0)), 1e-6);
  EXPECT_NEAR(t.ang_vel, 0.05 * (1 - std::exp(-0.25)), 1e-6);
  EXPECT_NEAR(t.action, 0.05 * (1 - std::exp(-0.25)), 1e-6);
  EXPECT_NEAR(t.action_rate, 0.2 * (1 - std::exp(-0.5)), 1e-6);
  EXPECT_EQ(t.action_jump, 0.f);  // off by default
  EXPECT_NEAR(t.total(), t.position + t.orientation - t.lin_vel - t.ang_vel - t.action - t.action_rate, 1e-6);
  EXPECT_NEAR(t.total(),
              std::exp(-0.5) + 2 * std::exp(-5.0) + 0.5 - 0.02 * (1 - std::exp(-9.0)) - 0.05 * (1 - std::exp(-0.25)) -
                  0.05 * (1 - std::exp(-0.25)) - 0.2 * (1 - std::exp(-0.5)),
              1e-5);
  // Yawed 90 degrees: angle 90, 1 - cos = 1.
  const float o2[kObsSize] = {0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(reward_terms(r, o2, a, a, 1.f).orientation, 0.5 * std::exp(-1.0 / 0.2), 1e-6);
  // Upside down (roll 180): R = diag(1,-1,-1), angle 180, 1 - cos = 2.
  const float o3[kObsSize] = {0, 0, 0, 1, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(reward_terms(r, o3, a, a, 1.f).orientation, 0.5 * std::exp(-2.0 / 0.2), 1e-6);
  // The linear term: minus w d (d = 0.5 m here).
  RewardConfig rl = r;
  rl.pos_linear_weight = 0.7;
  EXPECT_NEAR(reward_terms(rl, o, a, ap, 1.f).position, t.position - 0.35, 1e-6);
  // The arrive bonus: w inside the radius only (d = 0.5 m here; 0.04 m below).
  RewardConfig ra = r;
  ra.pos_arrive_weight = 1.5;
  ra.pos_arrive_radius = 0.05;
  EXPECT_NEAR(reward_terms(ra, o, a, ap, 1.f).position, t.position, 1e-6);
  const float near[kObsSize] = {0.04f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(reward_terms(ra, near, a, a, 1.f).position - reward_terms(r, near, a, a, 1.f).position, 1.5, 1e-6);
  // Rate scaling: at 650 Hz every term is 100/650 of the 100 Hz value.
  EXPECT_NEAR(reward_terms(r, o, a, ap, 100.f / 650.f).total(), t.total() * 100.0 / 650.0, 1e-6);
}

TEST(Reward, TiltAndYawTermsHandComputed) {
  RewardConfig r;
  r.ori_weight = 0;
  r.tilt_weight = 0.5;
  r.tilt_scale = 0.2;
  r.yaw_weight = 0.25;
  r.yaw_scale = 0.5;
  const float a[4] = {0, 0, 0, 0};
  // Level, yaw 0: both terms at their weights.
  const float level[kObsSize] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(reward_terms(r, level, a, a, 1.f).orientation, 0.75, 1e-6);
  // Level, yawed 180 deg: R = diag(-1, -1, 1); tilt full, heading 1 - cos = 2.
  const float yaw180[kObsSize] = {0, 0, 0, -1, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(reward_terms(r, yaw180, a, a, 1.f).orientation, 0.5 + 0.25 * std::exp(-2.0 / 0.5), 1e-6);
  // Rolled 60 deg about body x, yaw 0: R rows (1, 0, 0), (0, cos, -sin); tilt 1 - cos = 0.5, heading 0.
  const float c = 0.5f, sn = std::sqrt(3.f) / 2;
  const float roll60[kObsSize] = {0, 0, 0, 1, 0, 0, 0, c, -sn, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(reward_terms(r, roll60, a, a, 1.f).orientation, 0.5 * std::exp(-0.5 / 0.2) + 0.25, 1e-6);
  // Pitched straight up (body x along world z): no heading, counted as the worst (1 - cos = 2).
  const float nose_up[kObsSize] = {0, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(reward_terms(r, nose_up, a, a, 1.f).orientation, 0.5 * std::exp(-1.0 / 0.2) + 0.25 * std::exp(-2.0 / 0.5),
              1e-6);
  // The linear heading term: minus w x the angle, pi at 180 deg, 0 when level at yaw 0.
  r.yaw_linear_weight = 0.1;
  EXPECT_NEAR(reward_terms(r, level, a, a, 1.f).orientation, 0.75, 1e-6);
  EXPECT_NEAR(reward_terms(r, yaw180, a, a, 1.f).orientation, 0.5 + 0.25 * std::exp(-2.0 / 0.5) - 0.1 * M_PI, 1e-6);
  // Yawed 30 deg: R00 = cos 30, R10 = sin 30.
  const float c30 = std::cos(0.5236f), s30 = std::sin(0.5236f);
  const float yaw30[kObsSize] = {0, 0, 0, c30, -s30, 0, s30, c30, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(reward_terms(r, yaw30, a, a, 1.f).orientation,
              0.75 - 0.25 * (1 - std::exp(-(1 - c30) / 0.5)) - 0.1 * 0.5236, 1e-5);
}

namespace {
// A task that starts exactly at the target, level, at rest, without noise or randomization.
TaskConfig still_start_task() {
  TaskConfig task;
  task.init = InitRanges{0, 0, 0, 0, 0};
  task.randomization = Randomization{0, 0, 0, 0, 0, 0, 0};
  task.noise = ObsNoise{0, 0, 0, 0};
  return task;
}

// The action of hover thrust: each motor m g / 4; a = 2 T / 8 - 1.
float hover_action(const nnfc::sim::RobotConfig& robot) {
  return 2.f * static_cast<float>(robot.mass * 9.80665 / 4.0) / 8.f - 1.f;
}

// n vehicles holding hover thrust for `steps` policy steps: the last observations.
std::vector<float> hover_flight(const nnfc::sim::RobotConfig& robot, const TaskConfig& task, int n, std::uint64_t seed,
                                int steps) {
  PositionEnv env(robot, task, n, seed, 2);
  std::vector<float> obs(static_cast<std::size_t>(n) * kObsSize), rew(n);
  std::vector<std::uint8_t> done(n), tout(n);
  std::vector<float> act(static_cast<std::size_t>(n) * kActSize, hover_action(robot));
  env.reset(seed, obs.data());
  for (int t = 0; t < steps; ++t) env.step(act.data(), obs.data(), rew.data(), done.data(), tout.data());
  return obs;
}
}  // namespace

TEST(PositionEnv, TiltBeyondLimitIsACrash) {
  const auto robot = nnfc::sim::load_robot_config(robot_path());
  TaskConfig task;
  task.init = InitRanges{0, 30, 0, 0, 0};
  task.randomization = Randomization{0, 0, 0, 0, 1, 1, 0};
  // Starts tilt up to ~42 deg: with the limit at 1 deg every one ends at once, at 90 none does.
  for (double limit : {1.0, 90.0}) {
    task.crash_tilt_deg = limit;
    PositionEnv env(robot, task, 8, 3, 2);
    std::vector<float> obs(8 * kObsSize), rew(8);
    std::vector<std::uint8_t> done(8), tout(8);
    std::vector<float> act(8 * kActSize, hover_action(robot));
    env.reset(3, obs.data());
    env.step(act.data(), obs.data(), rew.data(), done.data(), tout.data());
    for (int i = 0; i < 8; ++i) {
      EXPECT_EQ(done[i] != 0, limit < 10) << "limit " << limit << " env " << i;
      EXPECT_FALSE(tout[i]);
    }
  }
}

TEST(PositionEnv, CrashEndsEpisodeWithoutTimeout) {
  const auto robot = nnfc::sim::load_robot_config(robot_path());
  TaskConfig task;
  task.crash_distance = 0.01;  // every random start (+-1 m) is already "crashed"
  PositionEnv env(robot, task, 8, 3, 2);
  std::vector<float> obs(8 * kObsSize), act(8 * kActSize, 0.f), rew(8);
  std::vector<std::uint8_t> done(8), tout(8);
  env.reset(3, obs.data());
  env.step(act.data(), obs.data(), rew.data(), done.data(), tout.data());
  for (int i = 0; i < 8; ++i) {
    EXPECT_TRUE(done[i]);
    EXPECT_FALSE(tout[i]);
    EXPECT_LT(rew[i], -task.reward.crash_penalty + 3.0);
  }
}

TEST(PositionEnv, HoverActionHoldsAltitudeAndSameSeedSameRun) {
  const auto robot = nnfc::sim::load_robot_config(robot_path());
  const TaskConfig task = still_start_task();
  const auto a = hover_flight(robot, task, 4, 5, 50), b = hover_flight(robot, task, 4, 5, 50);
  EXPECT_EQ(a, b);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(a[i * kObsSize + 2], 0.f, 0.01f);   // altitude error after 0.5 s of hover thrust
    EXPECT_NEAR(a[i * kObsSize + 11], 0.f, 0.02f);  // vertical velocity
  }
}

// randomization.wind_force_std replaces the robot config's random force in training: pushed with it, a
// vehicle holding hover thrust drifts off the target; with 0 it stays even on a gusty robot config.
TEST(PositionEnv, WindForceStdOverridesTheRobotsDisturbance) {
  auto robot = nnfc::sim::load_robot_config(robot_path());
  TaskConfig task = still_start_task();
  auto max_drift = [&](const nnfc::sim::RobotConfig& r, double wind) {
    task.randomization.wind_force_std = wind;
    const auto obs = hover_flight(r, task, 8, 3, 100);
    float d = 0;
    for (int i = 0; i < 8; ++i) d = std::max({d, std::abs(obs[i * kObsSize]), std::abs(obs[i * kObsSize + 1])});
    return d;
  };
  robot.disturbance.force_std = 0;
  EXPECT_LT(max_drift(robot, -1), 1e-3f);  // the robot's: none
  EXPECT_GT(max_drift(robot, 2), 0.05f);   // 2 N gusts for 1 s move a 1.7 kg vehicle by decimetres
  robot.disturbance.force_std = 2;
  EXPECT_GT(max_drift(robot, -1), 0.05f);
  EXPECT_LT(max_drift(robot, 0), 1e-3f);
}

// The wind curriculum: no gusts before wind_ramp_start_steps, all of wind_force_std from
// wind_ramp_end_steps on (8 vehicles x 100 policy steps = 800 env steps here).
TEST(PositionEnv, WindRampHoldsTheGustsBackUntilItsStart) {
  auto robot = nnfc::sim::load_robot_config(robot_path());
  robot.disturbance.force_std = 0;
  TaskConfig task = still_start_task();
  task.randomization.wind_force_std = 2;
  auto max_drift = [&](double start, double end) {
    task.randomization.wind_ramp_start_steps = start;
    task.randomization.wind_ramp_end_steps = end;
    const auto obs = hover_flight(robot, task, 8, 3, 100);
    float d = 0;
    for (int i = 0; i < 8; ++i) d = std::max({d, std::abs(obs[i * kObsSize]), std::abs(obs[i * kObsSize + 1])});
    return d;
  };
  EXPECT_LT(max_drift(1e6, 2e6), 1e-3f);  // not started yet
  EXPECT_GT(max_drift(0, 8), 0.05f);      // full after the first step
  EXPECT_GT(max_drift(0, 0), 0.05f);      // no ramp: from the start
}

// extf_k: the target the policy sees moves by -F / (mass k), F the external force estimated from the
// specific force and the thrust asked for, as the neural module leans. Only what the policy sees: the
// same seeds fly the same, and the difference is the gusts' push (2 N std) over mass x k.
TEST(PositionEnv, ExtfKLeansTheTargetIntoTheEstimatedForce) {
  auto robot = nnfc::sim::load_robot_config(robot_path());
  robot.disturbance.force_std = 0;
  TaskConfig task = still_start_task();
  auto pushes = [&](double wind) {
    task.randomization.wind_force_std = wind;
    task.extf_k = 0;
    const auto plain = hover_flight(robot, task, 8, 3, 100);
    task.extf_k = 10;
    const auto lean = hover_flight(robot, task, 8, 3, 100);
    std::vector<float> f;  // newtons of lean per vehicle: |shift| x mass x k
    for (int i = 0; i < 8; ++i) {
      const float dx = lean[i * kObsSize] - plain[i * kObsSize], dy = lean[i * kObsSize + 1] - plain[i * kObsSize + 1];
      EXPECT_EQ(lean[i * kObsSize + 2], plain[i * kObsSize + 2]) << "no vertical lean";
      EXPECT_EQ(lean[i * kObsSize + 9], plain[i * kObsSize + 9]) << "the flight itself is the same";
      f.push_back(std::hypot(dx, dy) * static_cast<float>(robot.mass) * 10.f);
    }
    return f;
  };
  for (float n : pushes(0)) EXPECT_LT(n, 0.05f) << "no push, no lean";
  float most = 0;
  for (float n : pushes(2)) most = std::max(most, n);
  EXPECT_GT(most, 0.5f);
  EXPECT_LT(most, 10.f);
  // extf_with_wind_ramp: the lean grows with the gusts' ramp; before it starts there is none. Starts at
  // up to 2 m/s: the drag is a force the estimate sees, gusts or not.
  task.init.velocity = 2;
  task.randomization.wind_ramp_start_steps = 1e6;
  task.randomization.wind_ramp_end_steps = 2e6;
  most = 0;
  for (float n : pushes(2)) most = std::max(most, n);
  EXPECT_GT(most, 0.01f) << "the drag, leaned into";
  task.extf_with_wind_ramp = true;
  for (float n : pushes(2)) EXPECT_EQ(n, 0.f) << "the ramp has not started: no lean";
}

// extf_tilt: the attitude the policy sees is relative to the tilt that holds the estimated force
// (NN_EXTF_TILT); position, velocity and the flight itself stay as they were.
TEST(PositionEnv, ExtfTiltTurnsTheAttitudeSeenIntoTheEstimatedForce) {
  auto robot = nnfc::sim::load_robot_config(robot_path());
  robot.disturbance.force_std = 0;
  TaskConfig task = still_start_task();
  task.randomization.wind_force_std = 2;
  task.extf_tilt = 0;
  const auto plain = hover_flight(robot, task, 8, 3, 100);
  task.extf_tilt = 1;
  const auto tilt = hover_flight(robot, task, 8, 3, 100);
  float most = 0, most_rate = 0;
  for (int i = 0; i < 8; ++i) {
    for (int j : {0, 1, 2, 9, 10, 11}) EXPECT_EQ(tilt[i * kObsSize + j], plain[i * kObsSize + j]) << "the same flight";
    // R02 and R12 of the body up axis (ENU): the tilt the policy sees.
    most = std::max(most, std::hypot(tilt[i * kObsSize + 5] - plain[i * kObsSize + 5],
                                     tilt[i * kObsSize + 8] - plain[i * kObsSize + 8]));
    for (int j = 12; j < 15; ++j)
      most_rate = std::max(most_rate, std::abs(tilt[i * kObsSize + j] - plain[i * kObsSize + j]));
  }
  EXPECT_GT(most, 0.02f) << "gusts of 2 N std on the x500 tilt what it sees by about 0.12";
  EXPECT_LT(most, 0.5f);
  // The rates it sees are relative to the tilt's turn (observation.h's relative_rates), as the module's.
  std::printf("rates seen up to %.4f rad/s off the body's\n", most_rate);
  EXPECT_GT(most_rate, 0.01f);
  EXPECT_LT(most_rate, 2.f);
}

// An episode's first observation, before any estimate: the zero estimate tilts nothing (and the tilt's
// state, fresh, gives no NaN).
TEST(PositionEnv, ExtfTiltStartsFromTheZeroEstimate) {
  auto robot = nnfc::sim::load_robot_config(robot_path());
  TaskConfig task = still_start_task();
  auto first = [&](double tilt) {
    task.extf_tilt = tilt;
    PositionEnv env(robot, task, 4, 3, 2);
    std::vector<float> obs(4 * kObsSize);
    env.reset(3, obs.data());
    return obs;
  };
  const auto plain = first(0), tilt = first(1);
  for (std::size_t k = 0; k < tilt.size(); ++k) {
    ASSERT_TRUE(std::isfinite(tilt[k])) << "observation " << k;
    EXPECT_NEAR(tilt[k], plain[k], 1e-6f) << "observation " << k;
  }
}

TEST(TaskConfig, ShippedConfigLoads) {
  const auto c = load_task_config(std::string(NNFC_SOURCE_DIR) + "/configs/tasks/position.yaml");
  EXPECT_GT(c.policy_rate_hz, 0);
  EXPECT_EQ(c.ppo.actor_hidden, (std::vector<int>{64, 32}));
}

// The CAPS perturbation is the observation noise model times a factor, in the 15-value layout.
TEST(TaskConfig, SpatialSmoothnessPerturbsLikeTheObservationNoise) {
  const auto c = parse_task_config(
      "observation_noise: {position: 0.001, euler: 0.002, velocity: 0.005, rates: 0.003}\n"
      "ppo: {spatial_smoothness_weight: 2,\n"
      "      spatial_smoothness_noise: {position: 10, euler: 10, velocity: 10, rates: 2}}\n",
      "t.yaml");
  EXPECT_FLOAT_EQ(c.ppo.spatial_weight, 2.f);
  ASSERT_EQ(c.ppo.spatial_std.size(), 15u);
  for (int k = 0; k < 15; ++k) {
    const float expected = k < 3 ? 0.01f : k < 9 ? 0.02f : k < 12 ? 0.05f : 0.006f;
    EXPECT_FLOAT_EQ(c.ppo.spatial_std[k], expected) << "observation " << k;
  }
  EXPECT_TRUE(parse_task_config("ppo: {spatial_smoothness_noise: {rates: 10}}\n", "t.yaml").ppo.spatial_std.empty());
  EXPECT_THROW(parse_task_config("ppo: {spatial_smoothness_noise: {gyro: 1}}\n", "t.yaml"), TaskConfigError);
}

// envelope_margin: one number tightens every limit group, a mapping only the groups it names; each group
// moves exactly its parameters (the thrust band about hover), a margin of 1 none.
TEST(TaskConfig, EnvelopeMarginPerLimitGroup) {
  using M = TaskConfig::EnvelopeMargin;
  EXPECT_EQ(parse_task_config("envelope_margin: 0.8\n", "t.yaml").envelope_margin, (M{0.8, 0.8, 0.8, 0.8, 0.8}));
  EXPECT_EQ(parse_task_config("envelope_margin: {rates: 0.7, thrust: 0.9}\n", "t.yaml").envelope_margin,
            (M{1, 0.7, 1, 1, 0.9}));
  EXPECT_EQ(parse_task_config("episode_s: 5\n", "t.yaml").envelope_margin, M{});
  EXPECT_THROW(parse_task_config("envelope_margin: {gyro: 0.8}\n", "t.yaml"), TaskConfigError);
  EXPECT_THROW(parse_task_config("envelope_margin: {rates: 0}\n", "t.yaml"), TaskConfigError);
  EXPECT_THROW(parse_task_config("envelope_margin: 1.5\n", "t.yaml"), TaskConfigError);

  const char* names[] = {"NN_MAX_TILT",    "NN_MAX_RATE", "NN_MAX_YAW_RATE", "NN_MAX_SPEED",
                         "NN_MAX_POS_ERR", "NN_THR_MIN",  "NN_THR_MAX"};
  auto tightened = [&](const M& m) {
    nnfc::core::Params p;
    EXPECT_EQ(p.add(nnfc::neural_control::kParams), nnfc::core::ParamResult::Ok);
    std::vector<float> before;
    for (const char* n : names) before.push_back(p.get(p.find(n)));
    tighten_envelope(p, m);
    std::vector<float> ratio;
    for (std::size_t k = 0; k < before.size(); ++k) {
      const float v = p.get(p.find(names[k]));
      ratio.push_back(k < 5 ? v / before[k] : (v - 1.f) / (before[k] - 1.f));  // the band about hover
    }
    return ratio;
  };
  const std::vector<float> none(7, 1.f);
  EXPECT_EQ(tightened(M{}), none);
  auto only = [&](std::initializer_list<int> which, float k) {
    std::vector<float> r = none;
    for (int i : which) r[i] = k;
    return r;
  };
  auto near = [](const std::vector<float>& a, const std::vector<float>& b) {
    for (std::size_t k = 0; k < a.size(); ++k)
      if (std::fabs(a[k] - b[k]) > 1e-5f) return false;
    return true;
  };
  EXPECT_TRUE(near(tightened(M{0.5, 1, 1, 1, 1}), only({0}, 0.5f)));
  EXPECT_TRUE(near(tightened(M{1, 0.5, 1, 1, 1}), only({1, 2}, 0.5f)));
  EXPECT_TRUE(near(tightened(M{1, 1, 0.5, 1, 1}), only({3}, 0.5f)));
  EXPECT_TRUE(near(tightened(M{1, 1, 1, 0.5, 1}), only({4}, 0.5f)));
  EXPECT_TRUE(near(tightened(M{1, 1, 1, 1, 0.5}), only({5, 6}, 0.5f)));
}

TEST(TaskConfig, ErrorsNameFileAndKey) {
  try {
    parse_task_config("reward:\n  pos_far_wieght: 1\n", "t.yaml");
    FAIL();
  } catch (const TaskConfigError& e) {
    EXPECT_STREQ(e.what(), "t.yaml: reward.pos_far_wieght: unknown key");
  }
  try {
    parse_task_config("policy_rate_hz: -5\n", "t.yaml");
    FAIL();
  } catch (const TaskConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml: policy_rate_hz: value -5"), std::string::npos);
  }
  EXPECT_THROW(parse_task_config("ppo: {activation: swish}\n", "t.yaml"), TaskConfigError);
  EXPECT_THROW(parse_task_config("ppo: {horizon: abc}\n", "t.yaml"), TaskConfigError);
  EXPECT_THROW(parse_task_config("crash_tilt_deg: 0\n", "t.yaml"), TaskConfigError);
  EXPECT_THROW(parse_task_config("reward: {yaw_scale: 0}\n", "t.yaml"), TaskConfigError);
  EXPECT_THROW(load_task_config("/nonexistent/task.yaml"), TaskConfigError);
}

TEST(Reward, ActionJumpCostsEachMotorsChangeBeyondTheLimitSquared) {
  RewardConfig r;
  r.action_jump_weight = 0.5;
  r.action_jump_limit = 0.2;
  const float o[kObsSize] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0};
  // Motor 0 to the floor from hover (-1 from 0: 0.8 beyond), motor 1 by 0.5 (0.3 beyond), motor 2 by 0.2
  // (at the limit: nothing), motor 3 back up by 1.5 (1.3 beyond).
  const float a[4] = {-1.f, 0.5f, 0.2f, 0.5f}, ap[4] = {0.f, 0.f, 0.f, -1.f};
  const RewardTerms t = reward_terms(r, o, a, ap, 1.f);
  EXPECT_NEAR(t.action_jump, 0.5 * (0.8 * 0.8 + 0.3 * 0.3 + 1.3 * 1.3), 1e-5);
  // Part of the total, scaled with the control step as every term is.
  RewardConfig off = r;
  off.action_jump_weight = 0;
  EXPECT_NEAR(reward_terms(off, o, a, ap, 1.f).total() - t.total(), t.action_jump, 1e-5);
  EXPECT_NEAR(reward_terms(r, o, a, ap, 0.5f).action_jump, 0.5f * t.action_jump, 1e-6);
  // Not saturating: twice the excess costs four times as much (the action-rate term costs about the same).
  const float a2[4] = {0.2f + 0.4f, 0, 0, 0}, a1[4] = {0.2f + 0.2f, 0, 0, 0}, z[4] = {0, 0, 0, 0};
  EXPECT_NEAR(reward_terms(r, o, a2, z, 1.f).action_jump, 4 * reward_terms(r, o, a1, z, 1.f).action_jump, 1e-5);
}

namespace {
// The heading error the policy sees: the body x axis in the observation's (held heading) frame.
double seen_yaw_deg(const float* o) { return std::atan2(o[6], o[3]) * 180.0 / M_PI; }
}  // namespace

TEST(PositionEnv, HeadingSlewTurnsTheHeldFrameAtTheSlewRate) {
  const auto robot = nnfc::sim::load_robot_config(robot_path());
  TaskConfig task = still_start_task();
  task.init.yaw_deg = 180;  // any heading
  task.episode_s = 100;     // no env's (staggered) episode ends within the run
  const float hover_a = hover_action(robot);
  auto run = [&](double slew, int steps) {
    task.heading_slew_deg_s = slew;
    PositionEnv env(robot, task, 8, 4, 2);
    std::vector<float> obs(8 * kObsSize), rew(8);
    std::vector<std::uint8_t> done(8), tout(8);
    std::vector<float> act(8 * kActSize, hover_a);  // equal thrusts: the vehicle keeps its heading
    env.reset(4, obs.data());
    std::vector<std::vector<double>> seen(8);
    for (int t = 0; t <= steps; ++t) {
      for (int i = 0; i < 8; ++i) seen[i].push_back(seen_yaw_deg(obs.data() + i * kObsSize));
      if (t < steps) env.step(act.data(), obs.data(), rew.data(), done.data(), tout.data());
    }
    return seen;
  };
  const auto at_once = run(0, 0), slewed = run(90, 50);
  for (int i = 0; i < 8; ++i) {
    const double start_error = at_once[i][0];  // the whole heading error in the first observation
    EXPECT_NEAR(slewed[i][0], 0.0, 1e-3) << "env " << i;
    // 90 deg/s at 100 Hz: the frame turns 0.9 deg per step toward the target's heading, the vehicle stays.
    for (int t : {10, 30, 50}) {
      const double expect = std::min(std::abs(start_error), 0.9 * t);
      EXPECT_NEAR(std::abs(slewed[i][t]), expect, 0.05) << "env " << i << " step " << t;
      if (expect > 0.1) {
        EXPECT_EQ(slewed[i][t] > 0, start_error > 0) << "env " << i << " step " << t;
      }
    }
  }
}

TEST(PositionEnv, EnvelopeTerminationEndsTheEpisodeWhereTheModuleWouldFailOver) {
  const auto robot = nnfc::sim::load_robot_config(robot_path());
  TaskConfig task = still_start_task();
  task.crash_distance = 1000;  // only the envelope ends an episode here
  // Motors 0 and 3 full, 1 and 2 off: a roll/pitch flip that passes NN_MAX_RATE (500 deg/s) within
  // tenths of a second, long before the vehicle flies far.
  std::vector<float> act(4 * kActSize);
  for (int i = 0; i < 4; ++i) {
    act[i * kActSize + 0] = act[i * kActSize + 3] = 1.f;
    act[i * kActSize + 1] = act[i * kActSize + 2] = -1.f;
  }
  auto first_done = [&](bool envelope) {
    task.envelope_termination = envelope;
    PositionEnv env(robot, task, 4, 7, 2);
    std::vector<float> obs(4 * kObsSize), rew(4);
    std::vector<std::uint8_t> done(4), tout(4);
    env.reset(7, obs.data());
    for (int t = 0; t < 100; ++t) {
      env.step(act.data(), obs.data(), rew.data(), done.data(), tout.data());
      if (done[0]) {
        EXPECT_FALSE(tout[0]);
        EXPECT_LT(rew[0], -task.reward.crash_penalty + 3.0);
        return t;
      }
    }
    return -1;
  };
  const int with = first_done(true), without = first_done(false);
  EXPECT_GT(with, 1);   // the first step, judged on the start itself, passes
  EXPECT_LT(with, 40);  // and the flip trips within 0.4 s
  EXPECT_EQ(without, -1);
  // A training margin trips the same flip earlier (every limit x 0.5).
  task.envelope_margin = {0.5, 0.5, 0.5, 0.5, 0.5};
  const int tight = first_done(true);
  EXPECT_GT(tight, 1);
  EXPECT_LT(tight, with);
}
