// The square mission's timeline, exactly: 10 Hz on a grid from the start, hold, four corners, back, done
// at 6T; silent while the active mode takes no external setpoints; reverse order with NN_TEST_CLK 0.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "boards/sitl/sitl_board.h"
#include "modules/setpoint_square/setpoint_square.h"

namespace nnfc {
namespace {

struct Board : boards::BareBoard {
  setpoint_square::SetpointSquare square{ctx};
  std::vector<msg::trajectory_setpoint_s> published;
  core::Subscription<msg::trajectory_setpoint_s> sub{topics.trajectory_setpoint};
  uint64_t k = 0;  // gyro ticks

  Board() { EXPECT_TRUE(square.init()); }
  void set_external(bool on) {
    msg::vehicle_control_mode_s m{};
    m.flag_external_setpoint = on;
    topics.vehicle_control_mode.publish(m);
  }
  void start() {
    msg::vehicle_command_s c{};
    c.command = msg::vehicle_command_s::kMissionStart;
    topics.vehicle_command.publish(c);
  }
  // Gyro-rate ticks (650 Hz: periods of 1538/1539 us) for `seconds`.
  void run(double seconds) {
    const uint64_t end = clock.now_us() + uint64_t(seconds * 1e6);
    while (clock.now_us() < end) {
      ++k;
      clock.set_us(uint64_t(std::llround(k * 1e6 / 650.0)));
      topics.vehicle_angular_velocity.publish(msg::vehicle_angular_velocity_s{});
      queue.run_pending();
      msg::trajectory_setpoint_s s;
      if (sub.update(s)) published.push_back(s);
    }
  }
};

TEST(SetpointSquare, TimelineExactly) {
  Board b;
  b.set_external(true);
  b.run(0.5);
  EXPECT_TRUE(b.published.empty());  // not started
  b.start();
  b.run(31.0);
  const uint64_t t0 = b.published.at(0).timestamp;
  // One setpoint per 100 ms from the start (within one gyro period after each grid point).
  ASSERT_GE(b.published.size(), 310u);
  const float d = 0.7f;
  const float corner[6][2] = {{0, 0}, {d, d}, {d, -d}, {-d, -d}, {-d, d}, {0, 0}};
  for (size_t k = 0; k < 310; ++k) {
    const auto& s = b.published[k];
    const uint64_t grid = t0 + k * 100000;
    EXPECT_GE(s.timestamp, grid) << k;
    EXPECT_LT(s.timestamp, grid + 1539) << k;
    size_t seg = std::min<size_t>(k / 50, 5);  // T = 5 s = 50 ticks
    EXPECT_FLOAT_EQ(s.position[0], corner[seg][0]) << k;
    EXPECT_FLOAT_EQ(s.position[1], corner[seg][1]) << k;
    EXPECT_FLOAT_EQ(s.position[2], -1.f) << k;
    EXPECT_FLOAT_EQ(s.yaw, 0.f);
    EXPECT_TRUE(std::isnan(s.velocity[0]));
  }
  // Done exactly at 6T = 30 s: the status says so from the tick at 30.0 s on, not before.
  EXPECT_TRUE(b.square.finished());
  EXPECT_FALSE(b.topics.mission_status.latest().running);
}

TEST(SetpointSquare, FinishesAtSixT) {
  Board b;
  b.set_external(true);
  b.start();
  b.run(29.95);
  EXPECT_FALSE(b.square.finished());
  b.run(0.1);
  EXPECT_TRUE(b.square.finished());
}

TEST(SetpointSquare, ReverseOrderAndParameters) {
  Board b;
  ASSERT_EQ(b.params.set("NN_TEST_CLK", 0.f), core::ParamResult::Ok);
  ASSERT_EQ(b.params.set("NN_TEST_DIST", 1.f), core::ParamResult::Ok);
  ASSERT_EQ(b.params.set("NN_TEST_TIME", 1.f), core::ParamResult::Ok);
  b.set_external(true);
  b.start();
  b.run(6.5);
  const float corner[6][2] = {{0, 0}, {-1, 1}, {-1, -1}, {1, -1}, {1, 1}, {0, 0}};
  ASSERT_GE(b.published.size(), 60u);
  for (size_t k = 0; k < 60; ++k) {
    size_t seg = k / 10;
    EXPECT_FLOAT_EQ(b.published[k].position[0], corner[seg][0]) << k;
    EXPECT_FLOAT_EQ(b.published[k].position[1], corner[seg][1]) << k;
  }
  EXPECT_TRUE(b.square.finished());
}

TEST(SetpointSquare, ReadsItsParametersAgainWhenTheyChange) {
  // Names are resolved once at init; a value set mid-mission applies from the next setpoint on.
  Board b;
  b.set_external(true);
  b.start();
  b.run(6.0);  // in the first corner (d, d)
  EXPECT_FLOAT_EQ(b.published.back().position[0], 0.7f);
  ASSERT_EQ(b.params.set("NN_TEST_DIST", 1.2f), core::ParamResult::Ok);
  b.run(0.2);
  EXPECT_FLOAT_EQ(b.published.back().position[0], 1.2f);
  EXPECT_FLOAT_EQ(b.published.back().position[1], 1.2f);
}

TEST(SetpointSquare, SilentUnlessTheModeTakesExternalSetpoints) {
  Board b;
  b.set_external(false);
  b.start();
  b.run(2.0);
  EXPECT_TRUE(b.published.empty());
  EXPECT_TRUE(b.square.running());  // the timeline runs on
  b.set_external(true);
  b.run(0.5);
  ASSERT_FALSE(b.published.empty());
  EXPECT_FLOAT_EQ(b.published[0].position[0], 0.f);
  // Status at the last 10 Hz tick: 2.4 s into the mission (started 2.5 s ago, last tick within 0.1 s).
  EXPECT_NEAR(b.topics.mission_status.latest().elapsed, 2.4f, 0.002f);
}

}  // namespace
}  // namespace nnfc

namespace {
// The figure-eight: continuous at the segment boundaries, its feed-forward the derivative of its
// position, and its top speed the configured amplitudes allow (w sqrt(X^2 + 4 Y^2) at the crossing).
TEST(FigureEight, ContinuousWithConsistentFeedForwardAndTopSpeed) {
  nnfc::setpoint_square::Mission m;
  m.shape = nnfc::setpoint_square::Mission::kFigureEight;
  EXPECT_EQ(m.segments(), 3);
  EXPECT_FLOAT_EQ(m.duration(), 2 * m.period + m.f8_loops * m.f8_period);
  float p[3], v[3], a[3], q[3], vq[3], aq[3];
  double top = 0;
  const float h = 1e-3f;
  for (float t = 0; t < m.duration(); t += 0.01f) {
    const int seg = nnfc::setpoint_square::mission_setpoint(m, t, p, v, a);
    nnfc::setpoint_square::mission_setpoint(m, t + h, q, vq, aq);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(q[i], p[i], 0.01f) << "jump at t=" << t;
      if (seg == 1 && t + h < m.segment_end(1)) {
        EXPECT_NEAR((q[i] - p[i]) / h, v[i], 0.02f) << "t=" << t;
      }
    }
    EXPECT_FLOAT_EQ(p[2], -m.altitude);
    top = std::max(top, std::hypot(double(v[0]), double(v[1])));
  }
  const double w = 2 * M_PI / m.f8_period;
  EXPECT_NEAR(top, w * std::sqrt(m.f8_x * m.f8_x + 4 * m.f8_y * m.f8_y), 0.01);
  EXPECT_LE(top, 2.05);  // the mission's "up to 2 m/s"
  EXPECT_GE(top, 1.9);
}
}  // namespace
