// Losing the position estimate in flight (the motion-capture feed stops: SitlOptions::estimate_outage_*)
// in position mode and in the neural mode mid-manoeuvre. Position and land mode both need a position, so
// the commander's failsafe of last resort, descend, takes over: level attitude, the estimator's
// dead-reckoned vertical velocity, a soft touchdown, disarm; or position mode again where the estimate
// comes back in the air. Before it existed the neural mode latched, position and land were refused and
// the motors held the policy's last command until the pose returned.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "sim/robot_config.h"
#include "sitl/neural_controller.h"
#include "sitl/param_file.h"
#include "sitl/sitl.h"

namespace nc = nnfc::neural_control;
namespace sitl = nnfc::sitl;
namespace msg = nnfc::msg;
using nnfc::commander::Commander;

namespace {

std::string source(const std::string& rel) { return std::string(NNFC_SOURCE_DIR) + "/" + rel; }
bool ok(const msg::vehicle_command_ack_s& a) { return a.result == msg::vehicle_command_ack_s::kAccepted; }

struct Flight {
  std::unique_ptr<sitl::Sitl> sim;
  std::shared_ptr<nc::NeuralSitl> neural;
  // accel_bias_std: the accelerometer's bias (robot config; x500 0.05 m/s^2 per axis).
  explicit Flight(double accel_bias_std = -1) {
    auto robot = nnfc::sim::load_robot_config(source("configs/robots/x500.yaml"));
    if (accel_bias_std >= 0) robot.accel.bias_std = accel_bias_std;
    sim = std::make_unique<sitl::Sitl>(robot);
    sitl::load_param_file(source("configs/params/x500.yaml"), sim->params());
    sitl::load_param_file(source("configs/missions/square.yaml"), sim->params());
    neural = nc::add_neural_controller(*sim, "");  // the compiled-in shipped policy
  }
  void take_off(float altitude = 1.f) {  // at t = 0.5 s; in position mode at 1 m by about t = 4 s
    sim->run_for(0.5);
    ASSERT_TRUE(ok(sim->command(msg::vehicle_command_s::kComponentArmDisarm, 1)));
    ASSERT_TRUE(ok(sim->command(msg::vehicle_command_s::kNavTakeoff, 0, 0, altitude)));
    ASSERT_TRUE(sim->run_until([&] { return sim->commander().current_mode() == Commander::kPositionMode; }, 10));
  }
  double altitude() const { return -sim->vehicle().state().position.z(); }
};

// Watches the descent: when descend took over, the fastest sink and the vertical speed at touchdown,
// how far the vehicle drifted, and whether anything but mc_control drove the motors in descend.
struct DescentWatch {
  double outage_at = 0, descend_at = -1, touchdown_at = -1, disarm_at = -1;
  double max_sink = 0, touchdown_speed = 0, max_tilt_deg = 0, last_vz = 0;
  uint64_t neural_steps = 0, neural_steps_in_descend = 0;  // the policy stays silent in descend
  Eigen::Vector3f start{0, 0, 0};
  std::string reason;
  void attach(Flight& f, double outage) {
    outage_at = outage;
    f.sim->add_step_observer([this, &f](const sitl::Sitl& s) {
      const auto st = s.vehicle().state();
      const double t = s.time();
      sitl::Sitl& sim = *f.sim;
      if (descend_at < 0 && sim.commander().current_mode() == Commander::kDescendMode) {
        descend_at = t;
        start = st.position;
        reason = sim.topics().vehicle_status.latest().failsafe_reason;
      }
      if (descend_at < 0) {
        if (f.neural) neural_steps = f.neural->module->steps();
        return;
      }
      const double tilt = std::acos(
          std::clamp(1.0 - 2.0 * (st.attitude.x() * st.attitude.x() + st.attitude.y() * st.attitude.y()), -1.0, 1.0));
      max_tilt_deg = std::max(max_tilt_deg, tilt * 180 / M_PI);
      if (touchdown_at < 0) {
        if (s.vehicle().on_ground()) touchdown_at = t, touchdown_speed = last_vz;  // the contact zeroes it
        max_sink = std::max(max_sink, double(st.velocity.z()));
        last_vz = st.velocity.z();
      }
      if (f.neural && f.neural->module->steps() != neural_steps) ++neural_steps_in_descend;
      if (f.neural) neural_steps = f.neural->module->steps();
      if (disarm_at < 0 && !sim.commander().armed()) disarm_at = t;
    });
  }
};

// delay: COM_POS_FS_DELAY for a classical mode (1 s, PX4's default), 0 for the neural mode (its own fault at once);
// reason: the failsafe's.
void expect_soft_descent(Flight& f, DescentWatch& w, double drift_bar, double delay = 1.0,
                         const char* reason = "local position lost") {
  std::printf(
      "estimate lost at %.3f s: descend at %.3f, touchdown %.3f at %.2f m/s (max sink %.2f m/s, max tilt "
      "%.1f deg), disarmed %.3f\n",
      w.outage_at, w.descend_at, w.touchdown_at, w.touchdown_speed, w.max_sink, w.max_tilt_deg, w.disarm_at);
  ASSERT_GE(w.descend_at, 0) << "no descend failsafe";
  // The estimate is stale 100 ms after the last one, lost `delay` later; the commander acts on the next
  // control step.
  EXPECT_GT(w.descend_at - w.outage_at, 0.1 + delay - 0.012);
  EXPECT_LT(w.descend_at - w.outage_at, 0.1 + delay + 0.012 + 0.01);
  EXPECT_EQ(w.reason, reason);
  EXPECT_TRUE(f.sim->topics().vehicle_status.latest().failsafe);
  ASSERT_GE(w.touchdown_at, 0) << "never reached the ground";
  EXPECT_FALSE(f.sim->vehicle().crashed());
  EXPECT_LT(w.max_sink, 1.0) << "descends at MPC_LAND_SPEED (0.7 m/s), not falling";
  EXPECT_LT(w.touchdown_speed, 0.9);
  EXPECT_LT(w.max_tilt_deg, 20.0) << "level attitude";
  EXPECT_GT(w.touchdown_speed, 0.3) << "descending, not hovering";
  EXPECT_EQ(w.neural_steps_in_descend, 0u) << "mc_control flies descend, not the policy";
  const Eigen::Vector3f p = f.sim->vehicle().state().position;
  EXPECT_LT(std::hypot(p.x() - w.start.x(), p.y() - w.start.y()), drift_bar) << "no position: drifts only";
  ASSERT_GE(w.disarm_at, 0) << "not disarmed after touchdown";
  EXPECT_LT(w.disarm_at - w.touchdown_at, 2.0 + 2.0) << "COM_DISARM_LAND (2 s) after the land detector";
}

}  // namespace

TEST(PositionLoss, PositionModeDescendsAndDisarms) {
  Flight f;
  f.take_off();
  f.sim->run_for(2.0);
  const double outage = f.sim->time();
  f.sim->set_estimate_outage(outage, 60.0);
  DescentWatch w;
  w.attach(f, outage);
  f.sim->run_until([&] { return !f.sim->commander().armed(); }, 15.0);
  expect_soft_descent(f, w, 0.5);
  // Touchdown from 1 m at 0.7 m/s: about 1.5 s after the failsafe.
  EXPECT_LT(w.touchdown_at - w.descend_at, 3.0);
}

// From 3 m with an accelerometer bias of 0.3 m/s^2 per axis (6 sigma of the x500's): the estimator learned
// the vertical bias against the estimate before it was lost, so the dead-reckoned vz stays good over the
// ~4 s descent (unlearned, it would drift by ~1.2 m/s: no touchdown at 0.7 m/s, no land detection).
TEST(PositionLoss, BiasedAccelerometerFromThreeMetres) {
  Flight f(0.3);
  f.take_off(3.f);
  f.sim->run_for(4.0);
  ASSERT_NEAR(f.altitude(), 3.0, 0.2);
  const double outage = f.sim->time();
  f.sim->set_estimate_outage(outage, 60.0);
  DescentWatch w;
  w.attach(f, outage);
  f.sim->run_until([&] { return !f.sim->commander().armed(); }, 20.0);
  expect_soft_descent(f, w, 1.0);
}

TEST(PositionLoss, NeuralModeMidManoeuvreDescends) {
  // The square's first 1.4 m step starts 5 s after the mission; the outage comes 0.6 s into it.
  Flight f;
  f.take_off();
  ASSERT_TRUE(ok(f.sim->set_mode("neural")));
  f.sim->run_for(1.0);
  ASSERT_TRUE(ok(f.sim->command(msg::vehicle_command_s::kMissionStart)));
  f.sim->run_for(5.6);
  ASSERT_EQ(f.sim->commander().current_mode(), f.neural->mode_id);
  ASSERT_GT(f.sim->vehicle().state().velocity.head<2>().norm(), 0.3) << "mid-manoeuvre";
  const double outage = f.sim->time();
  f.sim->set_estimate_outage(outage, 60.0);
  DescentWatch w;
  w.attach(f, outage);
  f.sim->run_until([&] { return !f.sim->commander().armed(); }, 15.0);
  expect_soft_descent(f, w, 3.0, 0.0, "neural: local position stale");
}

TEST(PositionLoss, ShortOutageBackToPositionWhenTheEstimateReturns) {
  Flight f;
  f.take_off();
  f.sim->run_for(2.0);
  f.sim->set_estimate_outage(f.sim->time(), 1.5);
  f.sim->run_for(1.3);  // stale at 0.1 s, lost (COM_POS_FS_DELAY 1 s) at 1.1 s
  ASSERT_EQ(f.sim->commander().current_mode(), Commander::kDescendMode);
  const auto refused = f.sim->set_mode("position");
  EXPECT_FALSE(ok(refused)) << "position mode without a position";
  EXPECT_NE(std::string(refused.reason).find("local position"), std::string::npos) << refused.reason;
  // The estimate is back at 1.5 s; position mode once it has been fresh for 0.2 s.
  f.sim->run_for(0.25);
  EXPECT_EQ(f.sim->commander().current_mode(), Commander::kDescendMode) << "not on the first sample back";
  const double back = f.sim->time();
  ASSERT_TRUE(f.sim->run_until([&] { return f.sim->commander().current_mode() == Commander::kPositionMode; }, 0.3));
  EXPECT_GT(f.sim->time() - back, 0.1);
  EXPECT_STREQ(f.sim->topics().vehicle_status.latest().failsafe_reason, "local position back: holding");
  EXPECT_GT(f.altitude(), 0.5) << "descended at most ~0.45 m";
  f.sim->run_for(4.0);
  EXPECT_TRUE(f.sim->commander().armed());
  EXPECT_FALSE(f.sim->vehicle().on_ground());
  EXPECT_GT(f.altitude(), 0.4) << "position mode holds where it took over";
  EXPECT_LT(f.sim->vehicle().state().velocity.norm(), 0.2);
}

// A motion-capture dropout shorter than 100 ms + COM_POS_FS_DELAY: position mode rides through it.
TEST(PositionLoss, PositionModeRidesThroughAShortDropout) {
  Flight f;
  f.take_off();
  f.sim->run_for(2.0);
  const double z0 = f.altitude();
  f.sim->set_estimate_outage(f.sim->time(), 0.3);
  bool failsafe = false;
  double worst = 0;
  f.sim->add_step_observer([&](const sitl::Sitl& s) {
    failsafe = failsafe || f.sim->topics().vehicle_status.latest().failsafe;
    worst = std::max(worst, std::abs(-double(s.vehicle().state().position.z()) - z0));
  });
  f.sim->run_for(2.0);
  EXPECT_FALSE(failsafe);
  EXPECT_EQ(f.sim->commander().current_mode(), Commander::kPositionMode);
  EXPECT_LT(worst, 0.1) << "m of height lost or gained";
}
