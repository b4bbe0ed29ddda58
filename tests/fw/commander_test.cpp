// Commander transitions, allowed and refused (with their reasons), with fake estimates on the bus; a
// registered custom mode (as the neural mode will be) refusing entry, and failing safe to position mode.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "boards/sitl/sitl_board.h"
#include "modules/commander/commander.h"

namespace nnfc {
namespace {
using msg::vehicle_command_ack_s;
using msg::vehicle_command_s;

struct Board : boards::BareBoard {
  commander::Commander cmdr{ctx};
  float z = 0, vz = 0;
  bool publish_position = true;

  Board() {
    airframe.num_motors = 4;
    airframe.mass = 1.f;
    for (int j = 0; j < 4; ++j) airframe.motors[j] = {{0, 0, 0}, {0, 0, -1}, 0.02f, 10.f};
    EXPECT_TRUE(cmdr.init());
  }
  // Estimates at 650 Hz (position every tick: simplest), for `seconds`.
  void run(double seconds) {
    const uint64_t end = clock.now_us() + uint64_t(seconds * 1e6);
    while (clock.now_us() < end) {
      clock.advance_us(1538);
      const uint64_t now = clock.now_us();
      if (publish_position) {
        msg::vehicle_local_position_s lp{};
        lp.timestamp = lp.timestamp_sample = now;
        lp.z = z;
        lp.vz = vz;
        lp.xy_valid = lp.z_valid = lp.v_xy_valid = lp.v_z_valid = true;
        topics.vehicle_local_position.publish(lp);
      }
      msg::vehicle_attitude_s a{};
      a.timestamp = now;
      a.q[0] = 1;
      topics.vehicle_attitude.publish(a);
      msg::vehicle_angular_velocity_s w{};
      w.timestamp = now;
      topics.vehicle_angular_velocity.publish(w);
      queue.run_pending();
    }
  }
  vehicle_command_ack_s command(uint32_t c, float p1 = 0, float p2 = 0, float p7 = NAN) {
    vehicle_command_s cmd{};
    cmd.timestamp = clock.now_us();
    cmd.command = c;
    cmd.param1 = p1;
    cmd.param2 = p2;
    cmd.param7 = p7;
    topics.vehicle_command.publish(cmd);
    queue.run_pending();
    return topics.vehicle_command_ack.latest();
  }
  std::string mode() const { return topics.vehicle_status.latest().nav_state_name; }
};

constexpr uint8_t kOk = vehicle_command_ack_s::kAccepted, kDenied = vehicle_command_ack_s::kDenied;

TEST(Commander, ArmingNeedsFreshEstimates) {
  Board b;
  auto a = b.command(vehicle_command_s::kComponentArmDisarm, 1);
  EXPECT_EQ(a.result, kDenied);
  EXPECT_NE(std::string(a.reason).find("angular velocity"), std::string::npos) << a.reason;
  b.publish_position = false;
  b.run(0.2);
  a = b.command(vehicle_command_s::kComponentArmDisarm, 1);
  EXPECT_EQ(a.result, kDenied);
  EXPECT_NE(std::string(a.reason).find("local position"), std::string::npos) << a.reason;
  b.publish_position = true;
  b.run(0.05);
  a = b.command(vehicle_command_s::kComponentArmDisarm, 1);
  EXPECT_EQ(a.result, kOk) << a.reason;
  EXPECT_TRUE(b.cmdr.armed());
  b.run(0.01);
  EXPECT_EQ(b.topics.vehicle_status.latest().arming_state, msg::vehicle_status_s::kArmingStateArmed);
  EXPECT_TRUE(b.topics.vehicle_control_mode.latest().flag_armed);
}

TEST(Commander, TakeoffLandDisarmSequence) {
  Board b;
  b.run(0.1);
  EXPECT_EQ(b.command(vehicle_command_s::kNavTakeoff, 0, 0, 1.f).result, kDenied);  // not armed
  EXPECT_EQ(b.command(vehicle_command_s::kNavLand).result, kDenied);
  ASSERT_EQ(b.command(vehicle_command_s::kComponentArmDisarm, 1).result, kOk);
  ASSERT_EQ(b.command(vehicle_command_s::kNavTakeoff, 0, 0, 1.f).result, kOk);
  b.run(0.05);
  EXPECT_EQ(b.mode(), "takeoff");
  // The takeoff setpoint climbs at MPC_TKO_SPEED toward -1 m.
  EXPECT_LT(b.topics.trajectory_setpoint.latest().position[2], 0.f);
  b.z = -1.f;  // "reached"
  b.run(1.0);
  EXPECT_FALSE(b.cmdr.landed());
  EXPECT_EQ(b.mode(), "position");  // takeoff hands over when at altitude
  // In the air: plain disarm refused, with the reason.
  auto a = b.command(vehicle_command_s::kComponentArmDisarm, 0);
  EXPECT_EQ(a.result, kDenied);
  EXPECT_NE(std::string(a.reason).find("not landed"), std::string::npos);
  ASSERT_EQ(b.command(vehicle_command_s::kNavLand).result, kOk);
  b.run(0.1);
  EXPECT_EQ(b.mode(), "land");
  EXPECT_GT(b.topics.trajectory_setpoint.latest().velocity[2], 0.f);  // descending
  // Touchdown: still, and the controller asks for little thrust -> landed -> auto-disarm after COM_DISARM_LAND.
  b.z = 0;
  msg::vehicle_thrust_setpoint_s th{};
  th.xyz[2] = -0.05f;
  b.topics.vehicle_thrust_setpoint.publish(th);
  b.run(1.0);
  EXPECT_TRUE(b.cmdr.landed());
  EXPECT_TRUE(b.cmdr.armed());
  b.run(2.0);
  EXPECT_FALSE(b.cmdr.armed());
}

TEST(Commander, ForcedDisarmInAir) {
  Board b;
  b.run(0.1);
  ASSERT_EQ(b.command(vehicle_command_s::kComponentArmDisarm, 1).result, kOk);
  b.command(vehicle_command_s::kNavTakeoff, 0, 0, 1.f);
  b.z = -1;
  b.run(0.5);
  EXPECT_EQ(b.command(vehicle_command_s::kComponentArmDisarm, 0, vehicle_command_s::kForceMagic).result, kOk);
  EXPECT_FALSE(b.cmdr.armed());
}

// A mode like the neural one: drives the motors itself, refuses entry without its model, fails safe.
struct ModelMode final : commander::FlightMode {
  bool model_ok = false;
  const char* fail = nullptr;
  int entered = 0;
  const char* name() const override { return "neural"; }
  commander::ModeFlags flags() const override {
    commander::ModeFlags f;
    f.control_position = f.control_velocity = f.control_attitude = f.control_rates = f.control_allocation = false;
    f.external_setpoint = true;
    return f;
  }
  const char* entry_check(const commander::ModeInputs&) const override {
    return model_ok ? nullptr : "no loaded and verified model";
  }
  void on_enter(const commander::ModeInputs&) override { ++entered; }
  void update(const commander::ModeInputs&, commander::ModeOutput& out) override { out.failsafe_reason = fail; }
};

TEST(Commander, RegisteredModeSwitchingRefusalAndFailsafe) {
  Board b;
  ModelMode nn;
  const int id = b.cmdr.register_mode(nn);
  ASSERT_EQ(id, commander::Commander::kDescendMode + 1);  // after the built-in modes
  EXPECT_EQ(b.cmdr.register_mode(nn), -1);                // one name once
  EXPECT_EQ(b.cmdr.mode_id("neural"), id);
  b.run(0.1);
  // Not armable in this mode, and unknown ids are refused.
  auto a = b.command(vehicle_command_s::kDoSetMode, float(id));
  EXPECT_EQ(a.result, kDenied);
  EXPECT_EQ(b.command(vehicle_command_s::kDoSetMode, 42.f).result, kDenied);
  EXPECT_EQ(std::string(b.topics.vehicle_command_ack.latest().reason), "unknown flight mode id");
  ASSERT_EQ(b.command(vehicle_command_s::kComponentArmDisarm, 1).result, kOk);
  b.command(vehicle_command_s::kNavTakeoff, 0, 0, 1.f);
  b.z = -1;
  b.run(1.0);
  ASSERT_EQ(b.mode(), "position");
  // No model: refused with the mode's own reason; the vehicle stays in position mode.
  a = b.command(vehicle_command_s::kDoSetMode, float(id));
  EXPECT_EQ(a.result, kDenied);
  EXPECT_STREQ(a.reason, "no loaded and verified model");
  EXPECT_EQ(b.cmdr.current_mode(), commander::Commander::kPositionMode);
  // With the model: accepted; the control mode hands the motors to the mode's module.
  nn.model_ok = true;
  ASSERT_EQ(b.command(vehicle_command_s::kDoSetMode, float(id)).result, kOk);
  b.run(0.01);
  EXPECT_EQ(nn.entered, 1);
  const auto& cm = b.topics.vehicle_control_mode.latest();
  EXPECT_EQ(cm.nav_state, id);
  EXPECT_FALSE(cm.flag_control_allocation_enabled);
  EXPECT_TRUE(cm.flag_external_setpoint);
  EXPECT_EQ(b.mode(), "neural");
  // Switching back and forth any time.
  ASSERT_EQ(b.command(vehicle_command_s::kDoSetMode, 0.f).result, kOk);
  ASSERT_EQ(b.command(vehicle_command_s::kDoSetMode, float(id)).result, kOk);
  // The mode reports a failure: back to position mode on the next commander run, with the reason.
  nn.fail = "network output not finite";
  b.run(0.002);  // one gyro step
  EXPECT_EQ(b.cmdr.current_mode(), commander::Commander::kPositionMode);
  b.run(0.002);
  const auto& st = b.topics.vehicle_status.latest();
  EXPECT_TRUE(st.failsafe);
  EXPECT_STREQ(st.failsafe_reason, "network output not finite");
  EXPECT_TRUE(b.topics.vehicle_control_mode.latest().flag_control_allocation_enabled);
}

// A mode another module flies, registered by name: the commander knows it only from mode_status (no
// call into the module) and publishes the takeoff point on home_position at arming.
TEST(Commander, ExternalModeTalksThroughModeStatus) {
  Board b;
  const int id = b.cmdr.register_external_mode("neural");
  ASSERT_EQ(id, commander::Commander::kDescendMode + 1);  // after the built-in modes
  EXPECT_EQ(b.cmdr.register_external_mode("neural"), -1);
  EXPECT_EQ(b.cmdr.register_external_mode("a_name_over_15_chars"), -1);
  auto status = [&](bool ready, bool fault, const char* reason, float min_height = 0.5f) {
    msg::mode_status_s s{};
    s.timestamp = b.clock.now_us();
    s.nav_state = static_cast<uint8_t>(id);
    s.ready = ready, s.fault = fault, s.min_height = min_height;
    snprintf(s.reason, sizeof s.reason, "%s", reason);
    b.topics.mode_status.publish(s);
  };
  b.run(0.1);
  ASSERT_EQ(b.command(vehicle_command_s::kComponentArmDisarm, 1).result, kOk);
  ASSERT_TRUE(b.topics.home_position.published());
  EXPECT_EQ(b.topics.home_position.latest().z, 0.f);
  b.command(vehicle_command_s::kNavTakeoff, 0, 0, 1.f);
  b.z = -1;
  b.run(1.0);
  ASSERT_EQ(b.mode(), "position");
  auto a = b.command(vehicle_command_s::kDoSetMode, float(id));
  EXPECT_EQ(a.result, kDenied);
  EXPECT_STREQ(a.reason, "the mode's module has not reported");
  status(false, false, "no verified policy model loaded");
  a = b.command(vehicle_command_s::kDoSetMode, float(id));
  EXPECT_STREQ(a.reason, "no verified policy model loaded");
  status(true, false, "", 1.5f);  // 1 m up, under the module's floor
  a = b.command(vehicle_command_s::kDoSetMode, float(id));
  EXPECT_STREQ(a.reason, "below the mode's minimum height above the takeoff point");
  status(true, false, "");
  ASSERT_EQ(b.command(vehicle_command_s::kDoSetMode, float(id)).result, kOk);
  b.run(0.01);
  EXPECT_EQ(b.mode(), "neural");
  EXPECT_FALSE(b.topics.vehicle_control_mode.latest().flag_control_allocation_enabled);
  // The module reports a fault: position mode at the next run, with the module's reason.
  status(true, true, "neural: attitude stale");
  b.run(0.002);
  EXPECT_EQ(b.mode(), "position");
  EXPECT_STREQ(b.topics.vehicle_status.latest().failsafe_reason, "neural: attitude stale");
  // Entered again, that (earlier) fault is not a new one.
  b.run(0.01);
  ASSERT_EQ(b.command(vehicle_command_s::kDoSetMode, float(id)).result, kOk);
  b.run(0.05);
  EXPECT_EQ(b.mode(), "neural");
}

TEST(Commander, OffboardFailsSafeWhenSetpointsStop) {
  Board b;
  b.run(0.1);
  ASSERT_EQ(b.command(vehicle_command_s::kComponentArmDisarm, 1).result, kOk);
  b.command(vehicle_command_s::kNavTakeoff, 0, 0, 1.f);
  b.z = -1;
  b.run(1.0);
  ASSERT_EQ(b.mode(), "position");
  ASSERT_EQ(b.command(vehicle_command_s::kDoSetMode, float(commander::Commander::kOffboardMode)).result, kOk);
  b.run(0.9);  // no mission setpoints yet: waits COM_OF_LOSS_T (1 s)
  EXPECT_EQ(b.mode(), "offboard");
  b.run(0.2);
  EXPECT_EQ(b.mode(), "position");
  EXPECT_STREQ(b.topics.vehicle_status.latest().failsafe_reason, "offboard setpoints lost");
}

TEST(Commander, EveryCommandIsAnswered) {
  Board b;
  b.run(0.05);
  // Several commands published before the commander runs: none lost, each acknowledged.
  int acks = 0;
  struct AckCounter final : core::PublishCallback {
    int* n;
    void on_publish() override { ++*n; }
  } counter;
  counter.n = &acks;
  b.topics.vehicle_command_ack.register_callback(counter);
  vehicle_command_s c{};
  c.command = vehicle_command_s::kComponentArmDisarm;
  c.param1 = 1;
  b.topics.vehicle_command.publish(c);
  c.command = vehicle_command_s::kNavTakeoff;
  c.param7 = 1;
  b.topics.vehicle_command.publish(c);
  c.command = vehicle_command_s::kDoSetMode;
  c.param1 = 99;
  b.topics.vehicle_command.publish(c);
  b.queue.run_pending();
  EXPECT_EQ(acks, 3);
  EXPECT_EQ(b.mode(), "takeoff");
  b.topics.vehicle_command_ack.unregister_callback(counter);
}

}  // namespace
}  // namespace nnfc
