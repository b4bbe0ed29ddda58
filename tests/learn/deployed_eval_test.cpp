// The deployed eval flies each start as the firmware would: the policy on every gyro sample, on the
// estimator's (noisy, late) view of the vehicle, from starts that cover the missions.
#include <gtest/gtest.h>

#include <cmath>

#include "learn/evaluate.h"
#include "learn/position_task.h"
#include "learn/task_config.h"
#include "sim/motor_model.h"
#include "sim/robot_config.h"

using namespace nnfc::learn;

namespace {
std::string source(const std::string& p) { return std::string(NNFC_SOURCE_DIR) + "/" + p; }

struct X500Task {
  nnfc::sim::RobotConfig robot = nnfc::sim::load_robot_config(source("configs/robots/x500.yaml"));
  TaskConfig task = load_task_config(source("configs/tasks/position.yaml"));
  float hover_action() const {
    const double t = nnfc::sim::hover_thrust_per_motor(robot, nnfc::sim::kStandardGravity);
    return static_cast<float>(2 * (t - task.thrust_min) / (task.thrust_max - task.thrust_min) - 1);
  }
};
}  // namespace

TEST(DeployedEval, RunsThePolicyOnEveryGyroSampleOnTheEstimatorsView) {
  X500Task s;
  EvalOptions o = eval_options(s.task);
  o.starts = 6;
  o.duration_s = 1.0;
  o.trace_start = 0;
  const float a = s.hover_action();
  std::vector<std::array<float, 15>> seen;
  const BatchPolicy hover = [&](const float* obs, int n, float* act) {
    for (int i = 0; i < n * kActSize; ++i) act[i] = a;
    std::array<float, 15> x;
    std::copy_n(obs, 15, x.begin());
    seen.push_back(x);
  };
  const EvalResult r = evaluate_position(s.robot, s.task, hover, o);
  EXPECT_NEAR(r.control_rate_hz, s.robot.gyro.rate_hz, 1.0);
  // About a second of control steps, less the first estimate's latency.
  EXPECT_GT(r.trace.size(), 600u);
  EXPECT_LE(r.trace.size(), 650u);
  // Constant commands: no motion in the motors at all.
  EXPECT_DOUBLE_EQ(r.actuation.mean_abs_change, 0.0);
  EXPECT_DOUBLE_EQ(r.actuation.hold_std, 0.0);
  // Hovering in place never reaches a target up to 2 m away.
  EXPECT_EQ(r.successes, 0);
  // The starts cover the missions: somewhere beyond the old 1 m, none beyond 2 m per axis.
  double farthest = 0;
  for (const auto& row : r.trace) farthest = std::max(farthest, double(std::abs(row[1])));
  EXPECT_LE(farthest, 2.0 + 1.0 * o.duration_s + 0.05);
  // The position the policy sees is the estimator's vehicle_local_position, new at the estimate's rate
  // (100 Hz) and held between: over a second about 100 changes at 650 control steps. On the true state
  // it would change on every step.
  int changed = 0;
  for (size_t k = 1; k < r.trace.size(); ++k) changed += r.trace[k][1] != r.trace[k - 1][1];
  EXPECT_NEAR(changed, s.robot.estimate.rate_hz * o.duration_s, 5);
}

TEST(DeployedEval, IdealModeRunsAtTheTaskRate) {
  X500Task s;
  EvalOptions o = eval_options(s.task);
  o.deployed = false;
  o.starts = 4;
  o.duration_s = 1.0;
  const float a = s.hover_action();
  const BatchPolicy hover = [&](const float*, int n, float* act) {
    for (int i = 0; i < n * kActSize; ++i) act[i] = a;
  };
  const EvalResult r = evaluate_position(s.robot, s.task, hover, o);
  EXPECT_DOUBLE_EQ(r.control_rate_hz, s.task.policy_rate_hz);
  EXPECT_DOUBLE_EQ(r.actuation.hold_std, 0.0);
}

TEST(DeployedEval, ChatteringCommandsScoreTheirSwing) {
  // Hover thrust plus a +-0.2 square wave at half the control rate on every motor: the hold std is the
  // square wave's amplitude in command units (command = sqrt(thrust / max) for the x500's curve).
  X500Task s;
  s.task.init.roll_pitch_deg = 0;  // level, at rest: the mean thrust is hover's, so no start drifts away
  s.task.init.rates = 0;
  EvalOptions o = eval_options(s.task);
  o.starts = 3;
  o.duration_s = 2.5;
  o.speed = 0;
  const float a = s.hover_action();
  int k = 0;
  const BatchPolicy chatter = [&](const float*, int n, float* act) {
    const float d = (k++ % 2) ? 0.2f : -0.2f;
    for (int i = 0; i < n * kActSize; ++i) act[i] = a + d;
  };
  const EvalResult r = evaluate_position(s.robot, s.task, chatter, o);
  ASSERT_LT(r.crashes, r.starts);
  auto command = [&](float action) {
    const double t = (action + 1) / 2 * (s.task.thrust_max - s.task.thrust_min) + s.task.thrust_min;
    return std::sqrt(t / s.robot.motors[0].max_thrust);
  };
  const double half_swing = (command(a + 0.2f) - command(a - 0.2f)) / 2;
  EXPECT_NEAR(r.actuation.hold_std, half_swing, 1e-3);
  EXPECT_NEAR(r.actuation.mean_abs_change, 2 * half_swing, 1e-3);
}
