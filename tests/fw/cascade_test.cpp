// Each stage of the cascade in closed loop with the simulator (x500, ideal sensors so the numbers are
// the controller's): the test registers a flight mode that switches the outer loops off and feeds the
// stage's setpoint itself, as PX4's attitude/velocity modes would.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/math.h"
#include "sitl/param_file.h"
#include "sitl/sitl.h"

namespace nnfc {
namespace {
using msg::vehicle_command_ack_s;
using msg::vehicle_command_s;
constexpr float kDeg = 3.14159265f / 180.f;

struct StageMode final : commander::FlightMode {
  commander::ModeFlags f;
  int fail_after = -1;  // commander runs until an injected failure (-1: never)
  int runs = 0;
  const char* name() const override { return "stage_test"; }
  commander::ModeFlags flags() const override { return f; }
  void on_enter(const commander::ModeInputs&) override { runs = 0; }
  void update(const commander::ModeInputs&, commander::ModeOutput& out) override {
    if (fail_after >= 0 && ++runs > fail_after) out.failsafe_reason = "injected fault";
  }
};

struct Rig {
  sim::RobotConfig robot;
  std::unique_ptr<sitl::Sitl> sitl;
  StageMode mode;
  explicit Rig(const char* name, commander::ModeFlags flags) {
    robot = sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/" + name + ".yaml");
    sitl::SitlOptions o;
    o.sensor_noise = false;
    o.disturbances = false;
    sitl = std::make_unique<sitl::Sitl>(robot, o);
    sitl::load_param_file(std::string(NNFC_SOURCE_DIR) + "/configs/params/" + name + ".yaml", sitl->params());
    flags.external_setpoint = true;  // the commander publishes no setpoint in it
    mode.f = flags;
    EXPECT_GE(sitl->commander().register_mode(mode), 0);
  }
  void hover_at_1m() {
    sitl->run_for(0.5);
    ASSERT_EQ(sitl->command(vehicle_command_s::kComponentArmDisarm, 1).result, vehicle_command_ack_s::kAccepted);
    ASSERT_EQ(sitl->command(vehicle_command_s::kNavTakeoff, 0, 0, 1.f).result, vehicle_command_ack_s::kAccepted);
    ASSERT_TRUE(sitl->run_until([&] { return sitl->commander().current_mode() == 0; }, 15));
    sitl->run_for(2.0);
  }
  float hover_thrust_normalized() const {
    return float(robot.mass * 9.80665 / sitl->mc_control().allocation().max_total_thrust());
  }
};

// 10 deg roll step: settles (within 1 deg) by 0.3 s, overshoot under 20% (issue bars).
TEST(Cascade, AttitudeStep10DegSettlesIn300msUnder20PercentOvershoot) {
  commander::ModeFlags f;
  f.control_position = f.control_velocity = false;
  Rig rig("x500", f);
  rig.hover_at_1m();
  auto& s = *rig.sitl;
  auto publish_att = [&](float roll) {
    msg::vehicle_attitude_setpoint_s a{};
    a.timestamp = s.now_us();
    core::Quat::from_euler(roll, 0, 0).to(a.q_d);
    a.thrust_body[2] = -rig.hover_thrust_normalized();
    s.topics().vehicle_attitude_setpoint.publish(a);
  };
  ASSERT_EQ(s.set_mode("stage_test").result, vehicle_command_ack_s::kAccepted);
  publish_att(0);
  s.run_for(0.5);
  publish_att(10 * kDeg);
  const double t0 = s.time();
  double max_roll = 0, worst_after_300ms = 0;
  while (s.time() - t0 < 1.0) {
    s.step();
    const auto q = s.vehicle().state().attitude;
    const float roll = core::Quat{q.w(), q.x(), q.y(), q.z()}.roll() / kDeg;
    max_roll = std::max<double>(max_roll, roll);
    if (s.time() - t0 >= 0.3) worst_after_300ms = std::max<double>(worst_after_300ms, std::fabs(roll - 10.0));
  }
  RecordProperty("max_roll_deg", std::to_string(max_roll));
  EXPECT_LT(max_roll, 12.0);  // < 20% overshoot
  EXPECT_GT(max_roll, 9.5);
  EXPECT_LT(worst_after_300ms, 1.0);  // settled (10% band) from 0.3 s on
}

// 1 m/s velocity step (north), altitude held. Bars from the loop design: MPC_XY_VEL_P_ACC = 3/s gives a
// first-order response with tau ~ 0.33 s behind the attitude loop (~0.1 s), so 90% by ~0.9 s; bars: 90%
// by 1.2 s, overshoot under 10%, within 5% from 2.5 s on. (Measured: see RecordProperty.)
TEST(Cascade, VelocityStep) {
  commander::ModeFlags f;
  f.control_position = false;
  Rig rig("x500", f);
  rig.hover_at_1m();
  auto& s = *rig.sitl;
  auto publish_vel = [&](float vx) {
    msg::trajectory_setpoint_s t{};
    t.timestamp = s.now_us();
    for (int i = 0; i < 3; ++i) t.position[i] = t.acceleration[i] = t.jerk[i] = NAN;
    t.velocity[0] = vx, t.velocity[1] = 0, t.velocity[2] = 0;
    t.yaw = 0, t.yawspeed = NAN;
    s.topics().trajectory_setpoint.publish(t);
  };
  ASSERT_EQ(s.set_mode("stage_test").result, vehicle_command_ack_s::kAccepted);
  publish_vel(0);
  s.run_for(0.5);
  publish_vel(1.f);
  const double t0 = s.time();
  double t90 = -1, vmax = 0, worst_late = 0;
  while (s.time() - t0 < 4.0) {
    s.step();
    const double v = s.vehicle().state().velocity.x();
    const double t = s.time() - t0;
    if (t90 < 0 && v >= 0.9) t90 = t;
    vmax = std::max(vmax, v);
    if (t >= 2.5) worst_late = std::max(worst_late, std::fabs(v - 1.0));
  }
  RecordProperty("t90_s", std::to_string(t90));
  RecordProperty("vmax", std::to_string(vmax));
  EXPECT_GT(t90, 0.3);  // a physical vehicle needs time to tilt and accelerate
  EXPECT_LT(t90, 1.2);
  EXPECT_LT(vmax, 1.10);
  EXPECT_LT(worst_late, 0.05);
  EXPECT_LT(std::fabs(s.vehicle().state().position.z() + 1.0), 0.1);  // altitude held meanwhile
}

// 1 m position step (east) in offboard mode. MPC_XY_P = 0.95/s: tau ~ 1.05 s plus the inner loops;
// bars: within 10 cm by 3.5 s, overshoot under 5 cm, within 2 cm from 6 s on.
TEST(Cascade, PositionStep) {
  commander::ModeFlags f;
  Rig rig("x500", f);
  rig.hover_at_1m();
  auto& s = *rig.sitl;
  const auto p0 = s.vehicle().state().position;
  auto publish_pos = [&](float y) {
    msg::trajectory_setpoint_s t{};
    t.timestamp = s.now_us();
    for (int i = 0; i < 3; ++i) t.velocity[i] = t.acceleration[i] = t.jerk[i] = NAN;
    t.position[0] = p0.x(), t.position[1] = y, t.position[2] = -1.f;
    t.yaw = 0, t.yawspeed = NAN;
    s.topics().trajectory_setpoint.publish(t);
  };
  ASSERT_EQ(s.set_mode("stage_test").result, vehicle_command_ack_s::kAccepted);
  publish_pos(p0.y());
  s.run_for(0.5);
  const float target = p0.y() + 1.f;
  publish_pos(target);
  const double t0 = s.time();
  double t10 = -1, ymax = -1e9, worst_late = 0;
  while (s.time() - t0 < 8.0) {
    s.step();
    if (s.steps() % 65 == 0) publish_pos(target);  // stream it as a mission would
    const double y = s.vehicle().state().position.y(), t = s.time() - t0;
    if (t10 < 0 && std::fabs(y - target) < 0.1) t10 = t;
    ymax = std::max(ymax, y);
    if (t >= 6.0) worst_late = std::max(worst_late, std::fabs(y - target));
  }
  RecordProperty("t10_s", std::to_string(t10));
  RecordProperty("overshoot_m", std::to_string(ymax - target));
  EXPECT_GT(t10, 0.5);
  EXPECT_LT(t10, 3.5);
  EXPECT_LT(ymax - target, 0.05);
  EXPECT_LT(worst_late, 0.02);
}

// Rate loop alone: a 1 rad/s roll-rate step. MC_ROLLRATE_P = 18/s alone gives tau = 55 ms, so 90% at
// ~0.13 s; the motors (12.5/25 ms) and the 40 Hz gyro filter add ~30 ms: bar 90% within 0.2 s (measured
// 0.125 s), overshoot under 25%.
TEST(Cascade, RateStep) {
  commander::ModeFlags f;
  f.control_position = f.control_velocity = f.control_attitude = false;
  Rig rig("x500", f);
  rig.hover_at_1m();
  auto& s = *rig.sitl;
  auto publish_rate = [&](float p) {
    msg::vehicle_rates_setpoint_s r{};
    r.timestamp = s.now_us();
    r.roll = p;
    r.thrust_body[2] = -rig.hover_thrust_normalized();
    s.topics().vehicle_rates_setpoint.publish(r);
  };
  ASSERT_EQ(s.set_mode("stage_test").result, vehicle_command_ack_s::kAccepted);
  publish_rate(0);
  s.run_for(0.2);
  publish_rate(1.f);
  const double t0 = s.time();
  double t90 = -1, pmax = 0;
  while (s.time() - t0 < 0.2) {
    s.step();
    const double p = s.vehicle().state().angular_velocity.x(), t = s.time() - t0;
    if (t90 < 0 && p >= 0.9) t90 = t;
    pmax = std::max(pmax, p);
  }
  publish_rate(0);
  s.run_for(0.3);
  RecordProperty("t90_s", std::to_string(t90));
  RecordProperty("pmax", std::to_string(pmax));
  EXPECT_GT(t90, 0.05);
  EXPECT_LT(t90, 0.2);
  EXPECT_LT(pmax, 1.25);
}

// Failsafe in flight: a mode that drives the motors itself (as the neural mode) reports a fault; the
// commander falls back to position mode on that run, and mc_control, running after it on the same gyro
// sample, drives the motors again in that very step; the vehicle holds its altitude.
TEST(Cascade, FailsafeBackToPositionModeRecovers) {
  commander::ModeFlags f;
  f.control_position = f.control_velocity = f.control_attitude = f.control_rates = f.control_allocation = false;
  Rig rig("x500", f);
  rig.mode.fail_after = 20;  // ~31 ms with the motors frozen at the last classical command
  rig.hover_at_1m();
  auto& s = *rig.sitl;
  ASSERT_EQ(s.set_mode("stage_test").result, vehicle_command_ack_s::kAccepted);
  const uint32_t motors_gen = s.topics().actuator_motors.generation();
  ASSERT_TRUE(s.run_until([&] { return s.commander().current_mode() == 0; }, 1.0));
  // Nobody drove the motors during the faulty mode; exactly one command since: the failsafe step's own.
  EXPECT_EQ(s.topics().actuator_motors.generation(), motors_gen + 1);
  double zmin = 0, zmax = -10;
  const double t0 = s.time();
  while (s.time() - t0 < 3.0) {
    s.step();
    zmin = std::min<double>(zmin, s.vehicle().state().position.z());
    zmax = std::max<double>(zmax, s.vehicle().state().position.z());
  }
  const auto& st = s.topics().vehicle_status.latest();
  EXPECT_TRUE(st.failsafe);
  EXPECT_STREQ(st.failsafe_reason, "injected fault");
  EXPECT_STREQ(st.nav_state_name, "position");
  EXPECT_GT(zmin, -1.1);
  EXPECT_LT(zmax, -0.9);
  EXPECT_FALSE(s.vehicle().on_ground());
}

}  // namespace
}  // namespace nnfc
