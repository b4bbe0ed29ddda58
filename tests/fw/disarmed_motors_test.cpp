// Disarmed means motors off whichever stack flew: mc_control publishes actuator_motors as off (NaN, PX4's
// "disarmed") on every control step while disarmed, also after a flight in a mode whose motors another
// module commanded (the neural mode: allocation flag off), so the last flying command is never held.
#include <gtest/gtest.h>

#include <cmath>

#include "boards/sitl/sitl_board.h"
#include "modules/mc_control/mc_control.h"
#include "sitl/sitl.h"

namespace nnfc {
namespace {

struct Board : boards::BareBoard {
  mc_control::McControl mc{ctx};
  Board() {
    airframe.num_motors = 4;
    airframe.mass = 1.f;
    const float p = 0.2f;
    const float pos[4][2] = {{p, p}, {-p, -p}, {p, -p}, {-p, p}};
    const float km[4] = {0.02f, 0.02f, -0.02f, -0.02f};
    for (int j = 0; j < 4; ++j) airframe.motors[j] = {{pos[j][0], pos[j][1], 0}, {0, 0, -1}, km[j], 10.f};
    EXPECT_TRUE(mc.init());
  }
  // One control step: the commander's mode (armed or not, allocation owned by mc_control or not).
  void step(bool armed, bool allocation) {
    clock.advance_us(1538);
    msg::vehicle_control_mode_s cm{};
    cm.timestamp = clock.now_us();
    cm.flag_armed = armed;
    cm.flag_control_rates_enabled = allocation;
    cm.flag_control_allocation_enabled = allocation;
    topics.vehicle_control_mode.publish(cm);
    msg::vehicle_angular_velocity_s av{};
    av.timestamp = av.timestamp_sample = clock.now_us();
    topics.vehicle_angular_velocity.publish(av);
    queue.run_pending();
  }
};

void expect_off_every_step(Board& b, bool allocation) {
  for (int k = 0; k < 5; ++k) {
    const uint32_t before = b.topics.actuator_motors.generation();
    b.step(false, allocation);
    ASSERT_EQ(b.topics.actuator_motors.generation(), before + 1)
        << "step " << k << ": no actuator_motors while disarmed";
    for (int j = 0; j < msg::actuator_motors_s::kMaxMotors; ++j)
      EXPECT_TRUE(std::isnan(b.topics.actuator_motors.latest().control[j])) << "motor " << j;
  }
}

TEST(DisarmedMotors, OffInTheClassicalModes) {
  Board b;
  expect_off_every_step(b, true);
}

TEST(DisarmedMotors, OffAfterAModeWhoseMotorsAnotherModuleCommanded) {
  Board b;
  msg::actuator_motors_s flying{};
  for (int j = 0; j < 4; ++j) flying.control[j] = 0.6f;
  b.topics.actuator_motors.publish(flying);  // the neural module's last command in flight
  b.step(true, false);                       // armed, another module owns the motors: mc_control silent
  EXPECT_FLOAT_EQ(b.topics.actuator_motors.latest().control[0], 0.6f);
  expect_off_every_step(b, false);
}

TEST(DisarmedMotors, SitlMotorsStopAfterTheFlight) {
  const auto robot = sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/x500.yaml");
  sitl::Sitl s(robot);
  s.run_for(0.2);
  for (float c : s.applied_commands()) EXPECT_EQ(c, 0.f);
  EXPECT_TRUE(std::isnan(s.topics().actuator_motors.latest().control[0]));
}

}  // namespace
}  // namespace nnfc
