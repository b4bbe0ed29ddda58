// The deployed eval flies each start as the firmware would: the policy on every gyro sample, on the
// estimator's (noisy, late) view of the vehicle, from starts that cover the missions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/params.h"
#include "learn/evaluate.h"
#include "learn/position_task.h"
#include "learn/task_config.h"
#include "modules/neural_control/neural_control_params.h"
#include "modules/neural_control/neural_fault.h"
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
  // The held heading at the target's at once (NN_YAW_SLEW 0): the observation's frame stays put, so the
  // position it shows changes only when the estimate does (a slewing heading rotates it on every step).
  nnfc::core::Params p;
  ASSERT_EQ(p.add(nnfc::neural_control::kParams), nnfc::core::ParamResult::Ok);
  ASSERT_EQ(p.set("NN_YAW_SLEW", 0.f), nnfc::core::ParamResult::Ok);
  o.envelope_params = &p;
  o.hover_thrust_estimate = false;  // its scale would move the commands of a constant action
  o.extf_k = 0;                     // the lean would move the target with every accelerometer sample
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

  // Leaning into the external force as the module does (the task's extf_k): the target the policy sees
  // follows the board estimator's external force estimate, new on every accelerometer sample.
  o.extf_k = 10;
  const EvalResult lean = evaluate_position(s.robot, s.task, hover, o);
  int lean_changed = 0;
  for (size_t k = 1; k < lean.trace.size(); ++k) lean_changed += lean.trace[k][1] != lean.trace[k - 1][1];
  EXPECT_GT(lean_changed, 0.9 * lean.trace.size());
  // Tilting into it (the task's extf_tilt): the attitude seen moves off the one flown, the position does not.
  o.extf_k = 0;
  o.extf_tilt = 1;
  const EvalResult tilt = evaluate_position(s.robot, s.task, hover, o);
  ASSERT_EQ(tilt.trace.size(), r.trace.size());
  float most = 0, most_rate = 0;
  for (size_t k = 0; k < r.trace.size(); ++k) {
    EXPECT_EQ(tilt.trace[k][1], r.trace[k][1]) << "the same flight";
    most = std::max(most, std::abs(tilt.trace[k][1 + 5] - r.trace[k][1 + 5]));
    for (int j = 12; j < 15; ++j) most_rate = std::max(most_rate, std::abs(tilt.trace[k][1 + j] - r.trace[k][1 + j]));
  }
  EXPECT_GT(most, 1e-3f) << "the drag and the rotors' lag of the tumbling starts, tilted into";
  std::printf("tilt: attitude seen up to %.4f off, rates seen up to %.4f rad/s off\n", most, most_rate);
  EXPECT_GT(most_rate, 1e-2f) << "the rates seen relative to the tilt's turn";
}

// The neural module scales the policy's newtons by the board estimator's hover thrust estimate; the
// deployed eval flies the same commands. A constant action on tumbling starts: the estimate moves (drag
// along the thrust axis, the rotors' lag) and with it the commands; without it they stay put.
TEST(DeployedEval, CommandsFollowTheBoardsHoverThrustEstimate) {
  X500Task s;
  EvalOptions o = eval_options(s.task);
  o.starts = 4;
  o.duration_s = 2.0;
  o.envelope = false;
  const float a = s.hover_action();
  const BatchPolicy hover = [&](const float*, int n, float* act) {
    for (int i = 0; i < n * kActSize; ++i) act[i] = a;
  };
  const EvalResult on = evaluate_position(s.robot, s.task, hover, o);
  o.hover_thrust_estimate = false;
  const EvalResult off = evaluate_position(s.robot, s.task, hover, o);
  EXPECT_DOUBLE_EQ(off.actuation.mean_abs_change, 0.0);
  EXPECT_GT(on.actuation.mean_abs_change, 0.0);
  EXPECT_GT(on.actuation.hold_std, 1e-5);
  // A slow estimate on a nominal vehicle: it moves the commands by a fraction of a percent, not more.
  EXPECT_LT(on.actuation.hold_std, 0.005);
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
  // Its estimate reads the swing's lost thrust (the rotors' speed lags, thrust goes with its square) and
  // would scale the commands; the figures here are the curve's alone.
  o.hover_thrust_estimate = false;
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

namespace {
// Level, at rest, at the target: a policy holding hover thrust arrives at once and stays.
EvalOptions at_target(X500Task& s) {
  s.task.init.roll_pitch_deg = 0;
  s.task.init.rates = 0;
  s.task.init.yaw_deg = 0;
  EvalOptions o = eval_options(s.task);
  o.starts = 3;
  o.duration_s = 2.5;
  o.position = 0;
  o.speed = 0;
  o.reach_s = 0.5;
  return o;
}
}  // namespace

TEST(DeployedEval, TheNeuralModulesEnvelopeJudgesEveryStart) {
  using nnfc::neural_control::Fault;
  X500Task s;
  EvalOptions o = at_target(s);
  // A constant action holds the target only with the model's thrust: the hover thrust estimate reads the
  // accelerometer's bias (0.05 m/s^2 std) as up to 1% of thrust and the vehicle would drift 10-15 cm.
  o.hover_thrust_estimate = false;
  const float a = s.hover_action();
  const BatchPolicy hover = [&](const float*, int n, float* act) {
    for (int i = 0; i < n * kActSize; ++i) act[i] = a;
  };
  // With the defaults a hover at the target is no fault: every start succeeds.
  const EvalResult ok = evaluate_position(s.robot, s.task, hover, o);
  EXPECT_EQ(ok.envelope_trips, 0);
  EXPECT_EQ(ok.successes, o.starts);
  // Motors off from the first step, under a floor 3 m above the takeoff point (the target is 4 m up): the
  // start itself is fine (hovering there stops above the floor), the policy's command is not: the
  // envelope faults within tenths of a second, and a start it fails over is no success.
  nnfc::core::Params p;
  ASSERT_EQ(p.add(nnfc::neural_control::kParams), nnfc::core::ParamResult::Ok);
  ASSERT_EQ(p.set("NN_MIN_HGT", 3.f), nnfc::core::ParamResult::Ok);
  o.envelope_params = &p;
  const BatchPolicy off_motors = [&](const float*, int n, float* act) {
    for (int i = 0; i < n * kActSize; ++i) act[i] = -1.f;
  };
  const EvalResult low = evaluate_position(s.robot, s.task, off_motors, o);
  EXPECT_EQ(low.envelope_trips, o.starts);
  EXPECT_EQ(low.starts_redrawn, 0);
  EXPECT_EQ(low.successes, 0);
  // Motors off all along: the one change is the step from the hover command before the start to 0.
  const double hover_command =
      std::sqrt(nnfc::sim::hover_thrust_per_motor(s.robot, nnfc::sim::kStandardGravity) / s.robot.motors[0].max_thrust);
  for (const auto& st : low.per_start) {
    EXPECT_EQ(st.envelope_fault, static_cast<int>(Fault::kPredictedGround));
    EXPECT_LT(st.envelope_fault_s, 0.3);
    EXPECT_NEAR(st.actuation.max_abs_change, hover_command, 1e-6);
  }
  // The hover policy under that floor is no fault; without the envelope the falling flights trip nothing.
  EXPECT_EQ(evaluate_position(s.robot, s.task, hover, o).envelope_trips, 0);
  // The envelope judges the target as the policy sees it, leaned into the force estimate, as the module's
  // does: a lean as soft as k 0.001 reads the accelerometer's bias (0.05 m/s^2 std) as a push and moves the
  // target up to 1 m per axis off the hover, beyond an NN_MAX_POS_ERR of 0.3 m.
  nnfc::core::Params tight;
  ASSERT_EQ(tight.add(nnfc::neural_control::kParams), nnfc::core::ParamResult::Ok);
  ASSERT_EQ(tight.set("NN_MAX_POS_ERR", 0.3f), nnfc::core::ParamResult::Ok);
  o.envelope_params = &tight;
  EXPECT_EQ(evaluate_position(s.robot, s.task, hover, o).envelope_trips, 0) << "no lean";
  o.extf_k = 0.001;
  const EvalResult leaned = evaluate_position(s.robot, s.task, hover, o);
  EXPECT_EQ(leaned.envelope_trips, o.starts);
  for (const auto& st : leaned.per_start) EXPECT_EQ(st.envelope_fault, static_cast<int>(Fault::kPositionErrorLimit));
  o.extf_k = 0;
  o.envelope_params = &p;
  o.envelope = false;
  const EvalResult off = evaluate_position(s.robot, s.task, off_motors, o);
  EXPECT_EQ(off.envelope_trips, 0);
}

TEST(DeployedEval, StartsTheEnvelopeRefusesAreDrawnAgain) {
  // NN_MAX_SPEED 0.5 m/s under starts up to 1 m/s: about half the draws are refused as they stand (a
  // hover command in that state already faults); those are drawn again, so every start flown is one
  // the neural mode accepts. A floor above every start refuses all: a clear error, not a hang.
  X500Task s;
  EvalOptions o = eval_options(s.task);
  o.starts = 20;
  o.duration_s = 0.05;
  nnfc::core::Params p;
  ASSERT_EQ(p.add(nnfc::neural_control::kParams), nnfc::core::ParamResult::Ok);
  ASSERT_EQ(p.set("NN_MAX_SPEED", 0.5f), nnfc::core::ParamResult::Ok);
  o.envelope_params = &p;
  const float a = s.hover_action();
  const BatchPolicy hover = [&](const float*, int n, float* act) {
    for (int i = 0; i < n * kActSize; ++i) act[i] = a;
  };
  const EvalResult kept = evaluate_position(s.robot, s.task, hover, o);
  EXPECT_GT(kept.starts_redrawn, 5);
  EXPECT_EQ(kept.starts, o.starts);
  for (const auto& st : kept.per_start) EXPECT_LE(st.speed, 0.5f);
  o.envelope = false;  // every draw kept as drawn
  const EvalResult all = evaluate_position(s.robot, s.task, hover, o);
  EXPECT_EQ(all.starts_redrawn, 0);
  int fast = 0;
  for (const auto& st : all.per_start) fast += st.speed > 0.5f;
  EXPECT_GT(fast, 5);
  o.envelope = true;
  ASSERT_EQ(p.set("NN_MIN_HGT", 10.f), nnfc::core::ParamResult::Ok);  // the target is 4 m up
  EXPECT_THROW(evaluate_position(s.robot, s.task, hover, o), std::invalid_argument);
}

TEST(DeployedEval, TheHeldHeadingSlewsAsTheModulesDoes) {
  // The module holds the heading it was entered at and turns it toward the setpoint's (the target's ENU
  // yaw 0) at NN_YAW_SLEW, 90 deg/s, expressing the observation in the held heading's frame. A hovering
  // policy (no yaw torque) keeps the start's heading, so the yaw it sees grows at 90 deg/s from 0 until
  // it is the start's whole heading error; with NN_YAW_SLEW 0 it sees the whole error at once.
  X500Task s;
  EvalOptions o = at_target(s);
  s.task.init.yaw_deg = 180;  // after at_target, which levels and faces the start east
  o.starts = 8;
  o.duration_s = 0.05;
  const float a = s.hover_action();
  const BatchPolicy hover = [&](const float*, int n, float* act) {
    for (int i = 0; i < n * kActSize; ++i) act[i] = a;
  };
  // The start with the largest heading error.
  const EvalResult pick = evaluate_position(s.robot, s.task, hover, o);
  int k = 0;
  for (int i = 1; i < o.starts; ++i)
    if (std::abs(pick.per_start[i].yaw_error_deg) > std::abs(pick.per_start[k].yaw_error_deg)) k = i;
  const double yaw0 = pick.per_start[k].yaw_error_deg;
  ASSERT_GT(std::abs(yaw0), 90.0);
  o.trace_start = k;
  o.duration_s = 1.5;
  // Yaw of body x in the observation's frame: atan2(R10, R00) of the attitude rows (obs 6 and 3).
  auto seen_deg = [](const std::array<float, 20>& row) { return std::atan2(row[1 + 6], row[1 + 3]) * 57.29578; };
  const EvalResult r = evaluate_position(s.robot, s.task, hover, o);
  ASSERT_GT(r.trace.size(), 600u);
  for (const auto& row : r.trace) {
    const double expect = std::min(90.0 * row[0], std::abs(yaw0));  // row[0]: s from the start
    EXPECT_NEAR(std::abs(seen_deg(row)), expect, 2.5) << "t " << row[0];
  }
  nnfc::core::Params p;
  ASSERT_EQ(p.add(nnfc::neural_control::kParams), nnfc::core::ParamResult::Ok);
  ASSERT_EQ(p.set("NN_YAW_SLEW", 0.f), nnfc::core::ParamResult::Ok);
  o.envelope_params = &p;
  const EvalResult now = evaluate_position(s.robot, s.task, hover, o);
  for (const auto& row : now.trace) EXPECT_NEAR(std::abs(seen_deg(row)), std::abs(yaw0), 1.0) << "t " << row[0];
}

TEST(DeployedEval, AFlipTripsThePredictedTiltWithTheDefaults) {
  // Left motors full, right motors off (the adversarial suite's flip): the envelope's predicted tilt
  // faults within a few control steps, long before the vehicle is far from level.
  using nnfc::neural_control::Fault;
  X500Task s;
  EvalOptions o = at_target(s);
  o.duration_s = 0.5;
  const BatchPolicy flip = [&](const float*, int n, float* act) {
    for (int i = 0; i < n; ++i) {
      float* m = act + static_cast<std::size_t>(i) * kActSize;
      for (int j = 0; j < kActSize; ++j) m[j] = s.robot.motors[j].position[1] < 0 ? 1.f : -1.f;  // FRD: y < 0 left
    }
  };
  const EvalResult r = evaluate_position(s.robot, s.task, flip, o);
  EXPECT_EQ(r.envelope_trips, o.starts);
  for (const auto& st : r.per_start) {
    EXPECT_EQ(st.envelope_fault, static_cast<int>(Fault::kTiltLimit));
    EXPECT_LT(st.envelope_fault_s, 0.1);
  }
}
