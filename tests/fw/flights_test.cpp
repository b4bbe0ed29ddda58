// Whole flights through the square (arm, take off, square, land, disarm) with sensor noise and latency
// as configured, and the per-robot parameter files' error handling.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "sitl/param_file.h"
#include "sitl/square_flight.h"

namespace nnfc {
namespace {

sitl::SquareFlight fly(const char* name, const sitl::SitlOptions& o = {}) {
  auto robot = sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/" + name + ".yaml");
  sitl::Sitl s(robot, o);
  sitl::load_param_file(std::string(NNFC_SOURCE_DIR) + "/configs/params/" + name + ".yaml", s.params());
  sitl::load_param_file(std::string(NNFC_SOURCE_DIR) + "/configs/missions/square.yaml", s.params());
  return sitl::fly_square(s, {});
}

// Bars set from measured flights (seed 1, configs as committed), with margin:
//   x500: RMSE 0.442 m (the 1.4 m steps dominate it), hover 0.011 m, overshoot 0.005 m, corners in ~1.8 s.
//   lmf:  RMSE 0.444 m, hover 0.014 m.
// The RMSE floor for this mission is set by the steps themselves: an ideal first-order position loop with
// the default gain (0.95/s) would score ~0.42 m.
void check(const sitl::SquareFlight& f, double rmse_bar, double hover_bar) {
  const auto& s = f.summary;
  EXPECT_TRUE(s.completed) << s.failure;
  EXPECT_FALSE(s.crashed);
  EXPECT_EQ(s.failsafes, 0);
  EXPECT_LT(s.rmse, rmse_bar);
  EXPECT_GT(s.rmse, 0.3);  // a 1.4 m step every 5 s cannot be tracked better than this
  EXPECT_LT(s.hover_error, hover_bar);
  EXPECT_LT(s.max_overshoot, 0.05);
  for (double t : s.reach_time) {
    EXPECT_GT(t, 0.5);
    EXPECT_LT(t, 2.5);
  }
  EXPECT_LT(s.max_error, 1.45);
}

TEST(SquareFlight, X500) { check(fly("x500"), 0.47, 0.02); }
TEST(SquareFlight, Lmf) { check(fly("lmf"), 0.47, 0.025); }
TEST(SquareFlight, CrazyflieAndHexarotorFlyOnTheirParameterFiles) {
  check(fly("crazyflie"), 0.5, 0.04);
  check(fly("hexa"), 0.5, 0.04);
}

TEST(SquareFlight, SlowerMotorsStillFly) {
  sitl::SitlOptions o;
  o.vehicle_scales.motor_time_constant = 1.5;  // the paper's sim-to-real gap
  auto f = fly("x500", o);
  EXPECT_TRUE(f.summary.completed) << f.summary.failure;
  EXPECT_LT(f.summary.rmse, 0.5);
}

// The estimate dropping out for 1.5 s in the middle of the square (SitlOptions::estimate_outage_*): lost
// after 100 ms + COM_POS_FS_DELAY (1 s), back 0.4 s later; the summary names each failsafe with its time
// and reason; the vehicle does not crash.
TEST(SquareFlight, EstimateOutageFailsafesAreNamed) {
  sitl::SitlOptions o;
  o.estimate_outage_at_s = 15;
  o.estimate_outage_s = 1.5;
  auto f = fly("x500", o);
  EXPECT_FALSE(f.summary.crashed);
  ASSERT_EQ(f.summary.failsafe_events.size(), 2u);
  EXPECT_NE(f.summary.failsafe_events[0].find("descend: local position lost"), std::string::npos)
      << f.summary.failsafe_events[0];
  EXPECT_NE(f.summary.failsafe_events[1].find("position: local position back: holding"), std::string::npos)
      << f.summary.failsafe_events[1];
  EXPECT_EQ(f.summary.failsafes, 2);
}

TEST(SquareFlight, CsvHasOneRowPerSample) {
  auto f = fly("x500");
  const std::string path = testing::TempDir() + "/flight.csv";
  sitl::write_flight_csv(f, path);
  std::ifstream in(path);
  std::string line;
  size_t rows = 0;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,x,y,z,", 0), 0u);
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, f.samples.size());
  EXPECT_GT(rows, 5000u);
}

// `nnfc robustness` over seeds: a flight that failed after takeoff (its figures unscored, 0 in the
// summary) is counted as failed and left out of the means, never averaged in as RMSE 0.
TEST(SquareStats, FailedFlightsAreNotZeros) {
  sitl::SquareSummary ok;
  ok.completed = ok.scored = true;
  ok.rmse = 0.4, ok.max_overshoot = 0.02, ok.hover_error = 0.01;
  ok.actuation.hold_std = ok.actuation.hold_std_max = 0.006;
  sitl::SquareSummary lost;  // as fly_square leaves a flight whose mode was refused
  lost.failure = "mode 'neural' refused: no policy";
  lost.failsafes = 1;
  const auto two = sitl::square_stats({ok, lost, ok});
  EXPECT_EQ(two.flights, 3);
  EXPECT_EQ(two.finished, 2);
  EXPECT_EQ(two.failed, 1);
  EXPECT_EQ(two.failure, lost.failure);
  EXPECT_EQ(two.failsafes, 1);
  EXPECT_DOUBLE_EQ(two.rmse, 0.4);
  EXPECT_DOUBLE_EQ(two.hover, 0.01);
  EXPECT_DOUBLE_EQ(two.hold_std, 0.006);
  EXPECT_DOUBLE_EQ(two.overshoot, 0.02);

  // Saturation: the mean fraction over the finished flights, the worst one-step change.
  sitl::SquareSummary spiky = ok;
  ok.actuation.saturated_fraction = 0.002, ok.actuation.max_abs_change = 0.2;
  spiky.actuation.saturated_fraction = 0.004, spiky.actuation.max_abs_change = 0.6;
  const auto sat = sitl::square_stats({ok, lost, spiky});
  EXPECT_DOUBLE_EQ(sat.saturated, 0.003);
  EXPECT_DOUBLE_EQ(sat.max_change, 0.6);

  const auto none = sitl::square_stats({lost, lost});  // nothing finished: no figure exists
  EXPECT_EQ(none.failed, 2);
  EXPECT_TRUE(std::isnan(none.rmse));
  EXPECT_TRUE(std::isnan(none.overshoot));
  EXPECT_TRUE(std::isnan(none.hold_std_worst));
  EXPECT_TRUE(std::isnan(none.smooth));
  EXPECT_TRUE(std::isnan(none.saturated));
  EXPECT_TRUE(std::isnan(none.max_change));
}

TEST(ParamFile, ErrorsNameFileAndKey) {
  auto robot = sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/x500.yaml");
  sitl::Sitl s(robot);
  const std::string path = testing::TempDir() + "/bad_params.yaml";
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    std::ofstream(path) << text;
    try {
      sitl::load_param_file(path, s.params());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  expect_error("NO_SUCH_PARAM: 1\n", "NO_SUCH_PARAM");
  expect_error("MPC_XY_P: 99\n", "out of range");
  expect_error("MPC_XY_P: fast\n", "MPC_XY_P: not a number");
  expect_error("NN_TEST_CLK: 0.5\n", "NN_TEST_CLK");
  expect_error("[1, 2]\n", "map");
  EXPECT_THROW(sitl::apply_param_override("MPC_XY_P", s.params(), "--param"), std::runtime_error);
  sitl::apply_param_override("MPC_XY_P=1.2", s.params(), "--param");
  EXPECT_FLOAT_EQ(s.params().get(s.params().find("MPC_XY_P")), 1.2f);
}

}  // namespace
}  // namespace nnfc
