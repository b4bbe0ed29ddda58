// The neural_control module on a bare board (topics, params, clock, queue; no simulator, no commander):
// when it acts, what it publishes, the setpoint it tracks, and each failsafe check.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "boards/sitl/sitl_board.h"
#include "core/math.h"
#include "modules/neural_control/neural_control.h"
#include "policies.h"

namespace nc = nnfc::neural_control;
namespace nt = nnfc::neural_test;
namespace core = nnfc::core;
namespace msg = nnfc::msg;

namespace {

constexpr int kModeId = 5;

// A clock that moves by `step` every time it is read: makes inference take measurable time.
struct TickingClock final : core::Clock {
  mutable uint64_t t = 0;
  uint64_t step = 0;
  uint64_t now_us() const override { return t += step; }
};

struct Board : nnfc::boards::BareBoard {
  nc::NeuralControl neural{ctx};
  core::Subscription<msg::actuator_motors_s> motors{topics.actuator_motors};
  core::Subscription<msg::neural_control_s> report{topics.neural_control};
  nt::AlignedBlob policy;

  float q[4] = {1, 0, 0, 0};
  float pos[3] = {0, 0, -1};
  float vel[3] = {0, 0, 0};
  float rates[3] = {0, 0, 0};

  explicit Board(int motors_count = 4) {
    airframe.num_motors = motors_count;
    for (int i = 0; i < motors_count; ++i) airframe.motors[i].max_thrust = 20.f;
    airframe.mass = 1.656f;
    EXPECT_TRUE(neural.init());
    neural.set_mode_id(kModeId);
    clock.set_us(1000000);
  }
  void load(nt::AlignedBlob b) {
    policy = std::move(b);
    nnfc::nn::Error err;
    ASSERT_TRUE(neural.load_model(policy.data, policy.size, &err)) << err.message;
  }
  void set_mode(int nav_state, bool armed = true) {
    msg::vehicle_control_mode_s m{};
    m.timestamp = clock.now_us();
    m.nav_state = static_cast<uint8_t>(nav_state);
    m.flag_armed = armed;
    topics.vehicle_control_mode.publish(m);
  }
  void publish_attitude() {
    msg::vehicle_attitude_s a{};
    a.timestamp = a.timestamp_sample = clock.now_us();
    for (int i = 0; i < 4; ++i) a.q[i] = q[i];
    topics.vehicle_attitude.publish(a);
  }
  void publish_position() {
    msg::vehicle_local_position_s l{};
    l.timestamp = l.timestamp_sample = clock.now_us();
    l.x = pos[0], l.y = pos[1], l.z = pos[2];
    l.vx = vel[0], l.vy = vel[1], l.vz = vel[2];
    l.xy_valid = l.z_valid = l.v_xy_valid = l.v_z_valid = true;
    topics.vehicle_local_position.publish(l);
  }
  // Yaw defaults to east (NED heading pi/2): the policies' own heading, where the heading frame is the
  // plain observation of CONVENTIONS.md.
  void publish_setpoint(float x, float y, float z, float yaw = 1.5707963268f) {
    msg::trajectory_setpoint_s s{};
    s.timestamp = clock.now_us();
    s.position[0] = x, s.position[1] = y, s.position[2] = z;
    s.yaw = yaw;
    for (int i = 0; i < 3; ++i) s.velocity[i] = s.acceleration[i] = NAN;
    topics.trajectory_setpoint.publish(s);
  }
  // One control step: fresh estimates (unless told otherwise), then the gyro publish that triggers.
  void step(bool attitude = true, bool position = true, uint64_t dt_us = 1538) {
    clock.advance_us(dt_us);
    if (attitude) publish_attitude();
    if (position) publish_position();
    msg::vehicle_angular_velocity_s w{};
    w.timestamp = w.timestamp_sample = clock.now_us();
    for (int i = 0; i < 3; ++i) w.xyz[i] = rates[i];
    topics.vehicle_angular_velocity.publish(w);
    queue.run_pending();
  }
  bool motors_published(msg::actuator_motors_s* out = nullptr) {
    msg::actuator_motors_s m;
    bool got = motors.update(m);
    if (got && out) *out = m;
    return got;
  }
};

// The heading frame jumps to each setpoint's yaw (NN_YAW_SLEW 0), so a test sees the observation of
// the setpoint it publishes; HeldHeadingSlewsTowardTheSetpointYaw checks the slew.
std::unique_ptr<Board> flying(nt::AlignedBlob policy) {
  auto b = std::make_unique<Board>();
  b->load(std::move(policy));
  EXPECT_EQ(b->params.set("NN_YAW_SLEW", 0.f), core::ParamResult::Ok);
  b->set_mode(kModeId);
  return b;
}

}  // namespace

TEST(NeuralModule, ActsOnlyInItsModeWhileArmed) {
  auto b = std::make_unique<Board>();
  b->load(nt::constant_policy({0, 0, 0, 0}));
  b->step();
  EXPECT_FALSE(b->motors_published()) << "no vehicle_control_mode yet";
  b->set_mode(0);
  b->step();
  EXPECT_FALSE(b->motors_published()) << "position mode";
  b->set_mode(kModeId, false);
  b->step();
  EXPECT_FALSE(b->motors_published()) << "disarmed";
  b->set_mode(kModeId);
  b->step();
  EXPECT_TRUE(b->motors_published());
  EXPECT_TRUE(b->neural.active());
  b->set_mode(0);
  b->step();
  EXPECT_FALSE(b->motors_published());
  EXPECT_FALSE(b->neural.active());
}

TEST(NeuralModule, ActionsToMotorCommandsLinearCurve) {
  auto b = flying(nt::constant_policy({-1.f, 0.f, 0.5f, 1.f}));
  ASSERT_EQ(b->params.set("THR_MDL_FAC", 0.f), core::ParamResult::Ok);
  b->step();
  msg::actuator_motors_s m;
  ASSERT_TRUE(b->motors_published(&m));
  // T = 4 (a + 1) = 0, 4, 6, 8 N of 20 N motors.
  EXPECT_FLOAT_EQ(m.control[0], 0.f);
  EXPECT_FLOAT_EQ(m.control[1], 0.2f);
  EXPECT_FLOAT_EQ(m.control[2], 0.3f);
  EXPECT_FLOAT_EQ(m.control[3], 0.4f);
  for (int i = 4; i < 8; ++i) EXPECT_TRUE(std::isnan(m.control[i])) << "motor " << i + 1 << " absent";
  EXPECT_EQ(m.timestamp_sample, b->clock.now_us());
}

TEST(NeuralModule, ActionsClippedAndQuadraticCurve) {
  auto b = flying(nt::constant_policy({3.f, -7.f, 0.f, 0.5f}));
  ASSERT_EQ(b->params.set("THR_MDL_FAC", 1.f), core::ParamResult::Ok);
  b->step();
  msg::actuator_motors_s m;
  ASSERT_TRUE(b->motors_published(&m));
  EXPECT_FLOAT_EQ(m.control[0], std::sqrt(0.4f));  // a clipped to 1: 8 N
  EXPECT_FLOAT_EQ(m.control[1], 0.f);              // a clipped to -1: 0 N
  EXPECT_FLOAT_EQ(m.control[2], std::sqrt(0.2f));
  EXPECT_FLOAT_EQ(m.control[3], std::sqrt(0.3f));
  msg::neural_control_s r;
  ASSERT_TRUE(b->report.update(r));
  EXPECT_FLOAT_EQ(r.network_output[0], 3.f) << "the report has the raw network output";
  EXPECT_FLOAT_EQ(r.network_output[1], -7.f);
}

TEST(NeuralModule, ThrustRangeFromPolicyMetadata) {
  nnfc::exporter::PolicySpec spec = nnfc::exporter::x500_policy_spec();
  spec.thrust_min_n = 2;
  spec.thrust_max_n = 10;
  auto b = flying(nt::constant_policy({-1.f, 0.f, 1.f, 0.5f}, &spec));
  ASSERT_EQ(b->params.set("THR_MDL_FAC", 0.f), core::ParamResult::Ok);
  b->step();
  msg::actuator_motors_s m;
  ASSERT_TRUE(b->motors_published(&m));
  EXPECT_FLOAT_EQ(m.control[0], 0.1f);  // 2 N
  EXPECT_FLOAT_EQ(m.control[1], 0.3f);  // 6 N
  EXPECT_FLOAT_EQ(m.control[2], 0.5f);  // 10 N
  EXPECT_FLOAT_EQ(m.control[3], 0.4f);  // 8 N
}

TEST(NeuralModule, NetworkSeesTheObservation) {
  const int pick[4] = {1, 4, 10, 13};  // pos err ENU y, R01, vel ENU y, rate FLU y
  auto b = flying(nt::picking_policy(pick));
  b->step();  // enter: holds (0, 0, -1)
  b->publish_setpoint(0.5f, 0.25f, -1.5f);
  // Yaw +90: R_ENU<-FLU = I, so R01 = 0; pick R11 via a second check below.
  const float s = std::sqrt(0.5f);
  b->q[0] = s, b->q[3] = s;
  b->pos[0] = 0.1f;
  b->vel[0] = 0.7f, b->vel[1] = -0.2f;
  b->rates[1] = 0.3f;
  b->step();
  msg::neural_control_s r;
  ASSERT_TRUE(b->report.update(r));
  EXPECT_FLOAT_EQ(r.observation[0], 0.25f);        // east error
  EXPECT_FLOAT_EQ(r.observation[1], 0.5f - 0.1f);  // north error
  EXPECT_FLOAT_EQ(r.observation[2], 0.5f);         // up error: -1.5 set vs -1 -> 0.5 m higher
  EXPECT_NEAR(r.observation[3], 1.f, 1e-6f);
  EXPECT_NEAR(r.observation[7], 1.f, 1e-6f);
  EXPECT_FLOAT_EQ(r.observation[9], -0.2f);
  EXPECT_FLOAT_EQ(r.observation[10], 0.7f);
  EXPECT_FLOAT_EQ(r.observation[13], -0.3f);
  EXPECT_FLOAT_EQ(r.network_output[0], 0.4f);
  EXPECT_NEAR(r.network_output[1], 0.f, 1e-6f);
  EXPECT_FLOAT_EQ(r.network_output[2], 0.7f);
  EXPECT_FLOAT_EQ(r.network_output[3], -0.3f);
}

TEST(NeuralModule, ObservationInTheSetpointHeadingFrame) {
  // Facing north with the setpoint heading north and 1 m ahead: in the heading frame the policy sees
  // itself level at ENU yaw 0 (R = I) with the error along its x, as if it faced east with the target east.
  const int pick[4] = {0, 1, 3, 7};  // pos err x, y, R00, R11
  auto b = flying(nt::picking_policy(pick));
  b->step();
  b->publish_setpoint(1.f, 0.f, -1.f, 0.f);
  b->step();
  msg::neural_control_s r;
  ASSERT_TRUE(b->report.update(r));
  EXPECT_NEAR(r.network_output[0], 1.f, 1e-6f);
  EXPECT_NEAR(r.network_output[1], 0.f, 1e-6f);
  EXPECT_NEAR(r.network_output[2], 1.f, 1e-6f);
  EXPECT_NEAR(r.network_output[3], 1.f, 1e-6f);
  // Heading south (yaw 180): the same vehicle now faces away from its setpoint heading, R00 = R11 = -1,
  // and the target 1 m north is behind it.
  b->publish_setpoint(1.f, 0.f, -1.f, 3.14159265f);
  b->step();
  ASSERT_TRUE(b->report.update(r));
  EXPECT_NEAR(r.network_output[0], -1.f, 1e-5f);
  EXPECT_NEAR(r.network_output[1], 0.f, 1e-5f);
  EXPECT_NEAR(r.network_output[2], -1.f, 1e-5f);
  EXPECT_NEAR(r.network_output[3], -1.f, 1e-5f);
}

TEST(NeuralModule, HeldHeadingSlewsTowardTheSetpointYaw) {
  // Facing north, setpoint heading south: the frame turns at NN_YAW_SLEW (90 deg/s by default), so the
  // policy never sees more heading error than the slew allows, and arrives after 2 s.
  const int pick[4] = {3, 4, 6, 7};  // R00, R01, R10, R11 of the heading frame
  auto b = flying(nt::picking_policy(pick));
  ASSERT_EQ(b->params.set("NN_YAW_SLEW", 90.f), core::ParamResult::Ok);
  b->step();  // enter facing north
  const uint64_t dt_us = 1538;
  double held = 0;  // heading of the frame, deg, from R00 and R10 (cos and -sin of the frame's yaw offset)
  for (int i = 0; i < 1400; ++i) {  // 2.15 s
    b->publish_setpoint(0.f, 0.f, -1.f, 3.14159265f);
    b->step(true, true, dt_us);
    msg::neural_control_s r;
    ASSERT_TRUE(b->report.update(r));
    // The vehicle faces north; in a frame held at heading h it appears at ENU yaw h (NED north = ENU 90).
    const double seen = std::atan2(r.network_output[2], r.network_output[0]) * 180.0 / M_PI;
    const double expect = std::min(90.0 * (i + 1) * dt_us * 1e-6, 180.0);
    held = std::abs(seen);
    EXPECT_NEAR(held, expect, 0.5) << "step " << i;
  }
  EXPECT_NEAR(held, 180.0, 0.5);
}

TEST(NeuralModule, HoldsEntryPositionWithoutSetpoint) {
  const int pick[4] = {0, 1, 2, 0};
  auto b = std::make_unique<Board>();
  b->load(nt::picking_policy(pick));
  ASSERT_EQ(b->params.set("NN_YAW_SLEW", 0.f), core::ParamResult::Ok);
  b->publish_setpoint(9.f, 9.f, -9.f);  // before the mode: not ours to fly to
  b->pos[0] = 1, b->pos[1] = 2, b->pos[2] = -3;
  b->set_mode(kModeId);
  b->step();  // entry at (1, 2, -3)
  b->pos[0] = 1.5f, b->pos[2] = -2.8f;
  b->step();
  msg::neural_control_s r;
  ASSERT_TRUE(b->report.update(r));
  // Without a setpoint the heading held is the entry heading (north): in that frame the 0.5 m north
  // error lies along the policy's own x (ENU east).
  EXPECT_NEAR(r.observation[0], -0.5f, 1e-6f);
  EXPECT_NEAR(r.observation[1], 0.f, 1e-6f);
  EXPECT_NEAR(r.observation[2], 0.2f, 1e-6f);
  // A setpoint after entry is tracked; once setpoints stop (older than 0.5 s) the last one is held.
  b->publish_setpoint(2.f, 2.f, -3.f);
  b->step();
  ASSERT_TRUE(b->report.update(r));
  EXPECT_FLOAT_EQ(r.observation[1], 0.5f);
  EXPECT_FLOAT_EQ(r.observation[0], 0.f);
  b->publish_setpoint(2.5f, 2.f, -3.f);
  for (int i = 0; i < 330; ++i) b->step();
  ASSERT_TRUE(b->report.update(r));
  EXPECT_FLOAT_EQ(r.observation[1], 1.f);
  EXPECT_NEAR(r.observation[2], 0.2f, 1e-6f);
  // A NaN component (as land sets z) keeps the held value for that axis only.
  b->publish_setpoint(1.f, 2.f, NAN);
  b->step();
  ASSERT_TRUE(b->report.update(r));
  EXPECT_FLOAT_EQ(r.observation[1], -0.5f);
  EXPECT_NEAR(r.observation[2], 0.2f, 1e-6f);
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNone);
}

TEST(NeuralModule, NanOutputIsAFaultAndNoMotorCommand) {
  auto b = flying(nt::nan_policy());
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNonFiniteOutput);
  EXPECT_FALSE(b->motors_published());
  msg::neural_control_s r;
  ASSERT_TRUE(b->report.update(r)) << "the faulty step is reported";
  EXPECT_TRUE(std::isnan(r.network_output[0]));
}

TEST(NeuralModule, StaleInputs) {
  {  // attitude: ok at 40 ms old, fault beyond 50 ms
    auto b = flying(nt::constant_policy({0, 0, 0, 0}));
    b->step();
    for (int i = 0; i < 26; ++i) b->step(false);  // 26 x 1538 us = 40 ms
    EXPECT_EQ(b->neural.fault(), nc::Fault::kNone);
    for (int i = 0; i < 8; ++i) b->step(false);
    EXPECT_EQ(b->neural.fault(), nc::Fault::kStaleAttitude);
  }
  {  // position: fault beyond 100 ms
    auto b = flying(nt::constant_policy({0, 0, 0, 0}));
    b->step();
    for (int i = 0; i < 64; ++i) b->step(true, false);  // 98 ms
    EXPECT_EQ(b->neural.fault(), nc::Fault::kNone);
    b->step(true, false);
    b->step(true, false);
    EXPECT_EQ(b->neural.fault(), nc::Fault::kStalePosition);
  }
  {  // angular velocity: the triggering sample itself older than 10 ms
    auto b = flying(nt::constant_policy({0, 0, 0, 0}));
    b->step();
    msg::vehicle_angular_velocity_s w{};
    w.timestamp = b->clock.now_us();
    b->clock.advance_us(11000);
    b->publish_attitude();
    b->publish_position();
    b->topics.vehicle_angular_velocity.publish(w);
    b->queue.run_pending();
    EXPECT_EQ(b->neural.fault(), nc::Fault::kStaleAngularVelocity);
  }
  {  // never published position
    auto b = std::make_unique<Board>();
    b->load(nt::constant_policy({0, 0, 0, 0}));
    b->set_mode(kModeId);
    b->step(true, false);
    EXPECT_EQ(b->neural.fault(), nc::Fault::kStalePosition);
  }
}

TEST(NeuralModule, NonFiniteInput) {
  auto b = flying(nt::constant_policy({0, 0, 0, 0}));
  b->step();
  b->motors_published();
  b->vel[2] = NAN;
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNonFiniteInput);
  EXPECT_FALSE(b->motors_published());
}

TEST(NeuralModule, TiltLimit) {
  auto b = flying(nt::constant_policy({0, 0, 0, 0}));
  ASSERT_EQ(b->params.set("NN_MAX_TILT", 45.f), core::ParamResult::Ok);
  const float deg = nnfc::core::kPi / 180.f;
  b->q[0] = std::cos(40 * deg / 2), b->q[1] = std::sin(40 * deg / 2);  // 40 deg roll
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNone);
  b->q[0] = std::cos(50 * deg / 2), b->q[1] = 0, b->q[2] = std::sin(50 * deg / 2);  // 50 deg pitch
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kTiltLimit);
}

TEST(NeuralModule, PositionErrorLimit) {
  auto b = flying(nt::constant_policy({0, 0, 0, 0}));
  ASSERT_EQ(b->params.set("NN_MAX_POS_ERR", 2.f), core::ParamResult::Ok);
  b->step();
  b->publish_setpoint(1.f, 1.5f, -1.f);  // 1.80 m away
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNone);
  // The jump to 1.8 m anchored the far-setpoint bound there (1.8 > NN_MAX_POS_ERR - 0.5); moved away
  // 0.1 m per step (no more jumps) the fault comes with the first setpoint past 1.8 + 0.5 m.
  float z = -1.f;
  while (b->neural.fault() == nc::Fault::kNone && z > -3.f) {
    z -= 0.1f;
    b->publish_setpoint(1.f, 1.5f, z);
    b->step();
  }
  EXPECT_EQ(b->neural.fault(), nc::Fault::kPositionErrorLimit);
  EXPECT_NEAR(z, -2.5f, 0.01f) << "the first setpoint over 2.3 m away (2.35 m)";
  // Without the jump to 1.8 m the bound is NN_MAX_POS_ERR itself.
  auto c = flying(nt::constant_policy({0, 0, 0, 0}));
  ASSERT_EQ(c->params.set("NN_MAX_POS_ERR", 2.f), core::ParamResult::Ok);
  c->step();
  float x = 0;
  while (c->neural.fault() == nc::Fault::kNone && x < 3.f) {
    x += 0.1f;
    c->publish_setpoint(x, 0.f, -1.f);
    c->step();
  }
  EXPECT_EQ(c->neural.fault(), nc::Fault::kPositionErrorLimit);
  EXPECT_GT(x, 1.95f) << "not before NN_MAX_POS_ERR = 2 m";
  EXPECT_LT(x, 2.15f) << "at the first setpoint past it";
}

TEST(NeuralModule, InferenceOverBudgetAndTimings) {
  auto b = flying(nt::constant_policy({0, 0, 0, 0}));
  TickingClock slow;
  slow.step = 300;  // each read 300 us later: one inference "takes" 300 us
  b->neural.set_timing_clock(slow);
  ASSERT_EQ(b->params.set("NN_INF_BUDGET_US", 400.f), core::ParamResult::Ok);
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNone);
  msg::neural_control_s r;
  ASSERT_TRUE(b->report.update(r));
  EXPECT_EQ(r.inference_time, 300);
  EXPECT_GT(r.controller_time, r.inference_time);
  EXPECT_TRUE(b->motors_published());
  ASSERT_EQ(b->params.set("NN_INF_BUDGET_US", 299.f), core::ParamResult::Ok);
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kInferenceOverBudget);
  EXPECT_FALSE(b->motors_published()) << "one motor command from the good step only";
}

TEST(NeuralModule, BudgetJudgedOnModeledTimeWhenGiven) {
  auto b = flying(nt::constant_policy({0, 0, 0, 0}));
  ASSERT_EQ(b->params.set("NN_INF_BUDGET_US", 400.f), core::ParamResult::Ok);
  b->neural.set_modeled_inference_us(399);  // the board clock does not move: measured 0 us
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNone);
  b->neural.set_modeled_inference_us(401);
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kInferenceOverBudget);
}

// The envelope through the module: the takeoff point given on entry sets the floor; a command that
// takes the vehicle into it is never published.
TEST(NeuralModule, EnvelopeFloorFromTheTakeoffPoint) {
  for (bool with_home : {false, true}) {
    auto b = flying(nt::constant_policy({-1, -1, -1, -1}));  // zero thrust, 0.8 m up: 0.33 m to stop
    b->pos[2] = -0.8f;
    ASSERT_EQ(b->params.set("NN_THR_TIME", 10.f), core::ParamResult::Ok);  // not the thrust band
    if (with_home) {  // the takeoff point, as the commander publishes it at arming; read on entry
      msg::home_position_s h{};
      h.timestamp = b->clock.now_us();
      b->topics.home_position.publish(h);
    }
    nc::Fault f = nc::Fault::kNone;
    for (int i = 0; i < 200 && f == nc::Fault::kNone; ++i) {
      b->step();
      f = b->neural.fault();
    }
    EXPECT_EQ(f, with_home ? nc::Fault::kPredictedGround : nc::Fault::kNone)
        << with_home << " stop error^2 " << b->neural.envelope().figures().stop_error_sq << " thrust "
        << b->neural.envelope().figures().thrust_ratio;
  }
}

TEST(NeuralModule, EnvelopeStateChecksBeforeInference) {
  auto b = flying(nt::constant_policy({0, 0, 0, 0}));
  b->step();
  ASSERT_TRUE(b->motors_published());
  ASSERT_EQ(b->params.set("NN_MAX_TILT", 180.f), core::ParamResult::Ok);
  b->rates[0] = 800.f * nnfc::core::kPi / 180.f;  // over the default NN_MAX_RATE (after the rate filter)
  uint32_t steps = 0;
  for (int i = 0; i < 100 && b->neural.fault() == nc::Fault::kNone; ++i) {
    b->motors_published();
    steps = b->neural.steps();
    b->step();
  }
  EXPECT_EQ(b->neural.fault(), nc::Fault::kRateLimit);
  EXPECT_FALSE(b->motors_published()) << "the step that found it published nothing";
  EXPECT_EQ(b->neural.steps(), steps);
}

TEST(NeuralModule, FaultLatchedUntilModeEnteredAgain) {
  auto b = flying(nt::constant_policy({0, 0, 0, 0}));
  b->step();
  b->step(false, true, 60000);
  EXPECT_EQ(b->neural.fault(), nc::Fault::kStaleAttitude);
  b->motors_published();
  b->step();  // inputs fine again, still latched
  EXPECT_EQ(b->neural.fault(), nc::Fault::kStaleAttitude);
  EXPECT_FALSE(b->motors_published());
  b->set_mode(0);
  b->step();
  b->set_mode(kModeId);
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNone);
  EXPECT_TRUE(b->motors_published());
  // A switch away and back between two steps clears it too: the module sees the switch away as
  // vehicle_control_mode is published.
  b->step(false, true, 60000);
  EXPECT_NE(b->neural.fault(), nc::Fault::kNone);
  b->set_mode(0);
  b->set_mode(kModeId);
  b->motors_published();
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNone);
  EXPECT_TRUE(b->motors_published());
}

// What the commander learns about the mode, only from mode_status: readiness with the reason, the
// floor NN_MIN_HGT, each fault as it latches (with the time, so that an old one is told from a new one),
// and the fault cleared once the mode is flown again.
TEST(NeuralModule, ReportsReadinessAndFaultsOnModeStatus) {
  auto b = std::make_unique<Board>();  // set_mode_id() reported: no model yet
  core::Subscription<msg::mode_status_s> status{b->topics.mode_status};
  msg::mode_status_s s;
  ASSERT_TRUE(status.copy(s));
  EXPECT_EQ(s.nav_state, kModeId);
  EXPECT_FALSE(s.ready);
  EXPECT_STREQ(s.reason, "no verified policy model loaded");
  b->load(nt::constant_policy({0, 0, 0, 0}));
  ASSERT_TRUE(status.update(s));
  EXPECT_TRUE(s.ready);
  EXPECT_FALSE(s.fault);
  EXPECT_STREQ(s.reason, "");
  EXPECT_FLOAT_EQ(s.min_height, 0.5f);
  b->set_mode(kModeId);
  b->step();
  EXPECT_TRUE(b->motors_published());
  b->step(false, true, 60000);
  ASSERT_TRUE(status.update(s));
  EXPECT_TRUE(s.fault);
  EXPECT_STREQ(s.reason, "neural: attitude stale");
  EXPECT_EQ(s.timestamp, b->clock.now_us());
  b->set_mode(0);
  b->step();
  b->set_mode(kModeId);
  b->step();
  ASSERT_TRUE(status.update(s));
  EXPECT_FALSE(s.fault);
  EXPECT_TRUE(s.ready);
}

TEST(NeuralModule, RefusesModelsAndAirframesThatDoNotFit) {
  auto b = std::make_unique<Board>();
  EXPECT_STREQ(b->neural.entry_check(), "no verified policy model loaded");
  nt::AlignedBlob bad = nt::shaped_policy(15, 6);
  nnfc::nn::Error err;
  EXPECT_FALSE(b->neural.load_model(bad.data, bad.size, &err));
  EXPECT_NE(std::string(err.message).find("output"), std::string::npos) << err.message;
  EXPECT_FALSE(b->neural.model_ok());
  const unsigned char junk[64] = {1, 2, 3};
  EXPECT_FALSE(b->neural.load_model(junk, sizeof junk, &err));
  EXPECT_NE(err.message[0], '\0');
  b->set_mode(kModeId);
  b->step();
  EXPECT_EQ(b->neural.fault(), nc::Fault::kNoModel);
  EXPECT_FALSE(b->motors_published());

  auto hexa = std::make_unique<Board>(6);
  hexa->load(nt::constant_policy({0, 0, 0, 0}));
  EXPECT_NE(hexa->neural.entry_check(), nullptr);
}

TEST(NeuralModule, Px4X500PolicyHoversFacingEast) {
  // Level, at the setpoint, at rest, facing east (NED yaw +90 deg: R_ENU<-FLU = I, Aerial Gym's yaw 0):
  // the Aerial Gym policy asks for about the hover thrust, 1.656 kg * g / 4 = 4.06 N per motor.
  auto b = flying(nt::read_file(nt::px4_x500_policy_path()));
  const float s = std::sqrt(0.5f);
  b->q[0] = s, b->q[3] = s;
  b->step();
  msg::neural_control_s r;
  ASSERT_TRUE(b->report.update(r));
  float mean = 0;
  for (float a : r.network_output) {
    EXPECT_NEAR(a, 0.f, 0.2f);
    mean += (a + 1.f);  // 4 (a + 1) N, averaged over 4 motors
  }
  EXPECT_NEAR(mean, 1.656f * 9.80665f / 4.f, 0.2f);
}

TEST(NeuralModule, Px4X500PolicyTurnsNorthFacingVehicleToTheSetpointHeading) {
  // The policy holds ENU yaw 0 in the setpoint's heading frame: facing north with the setpoint heading
  // east, it yaws right (clockwise seen from above) with the counter-clockwise motors 1 and 2 (reaction
  // torque +z FRD).
  auto b = flying(nt::read_file(nt::px4_x500_policy_path()));
  b->step();
  b->publish_setpoint(0.f, 0.f, -1.f, 1.5707963268f);
  b->step();
  msg::neural_control_s r;
  ASSERT_TRUE(b->report.update(r));
  EXPECT_GT(r.network_output[0] + r.network_output[1], r.network_output[2] + r.network_output[3] + 2.f);
}
