#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "sim/motor_model.h"
#include "sim/robot_config.h"
#include "sim_test_util.h"

namespace nnfc::sim {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(SimRobotConfig, X500HasTheConventionsValues) {
  const RobotConfig r = load_robot_config(test::robot_path("x500"));
  EXPECT_EQ(r.name, "x500");
  EXPECT_DOUBLE_EQ(r.mass, 1.656);
  EXPECT_DOUBLE_EQ(r.inertia(0, 0), 0.0139);
  EXPECT_DOUBLE_EQ(r.inertia(1, 1), 0.0139);
  EXPECT_DOUBLE_EQ(r.inertia(2, 2), 0.0246);
  ASSERT_EQ(r.motors.size(), 4u);
  // PX4 quad-X order: 1 front-right, 2 rear-left, 3 front-left, 4 rear-right; directions [1, 1, -1, -1].
  const double xy[4][2] = {{0.174, 0.174}, {-0.174, -0.174}, {0.174, -0.174}, {-0.174, 0.174}};
  const int dir[4] = {1, 1, -1, -1};
  for (int j = 0; j < 4; ++j) {
    const MotorConfig& m = r.motors[static_cast<size_t>(j)];
    EXPECT_DOUBLE_EQ(m.position.x(), xy[j][0]) << j;
    EXPECT_DOUBLE_EQ(m.position.y(), xy[j][1]) << j;
    EXPECT_EQ(m.direction, dir[j]) << j;
    EXPECT_DOUBLE_EQ(m.max_thrust, 20.0);
    EXPECT_DOUBLE_EQ(m.time_constant_up, 0.0125);
    EXPECT_DOUBLE_EQ(m.time_constant_down, 0.025);
    EXPECT_DOUBLE_EQ(m.torque_coefficient, 0.025);
  }
}

TEST(SimRobotConfig, LmfHasTheConventionsValues) {
  const RobotConfig r = load_robot_config(test::robot_path("lmf"));
  EXPECT_DOUBLE_EQ(r.mass, 1.235);
  EXPECT_DOUBLE_EQ(r.inertia(0, 0), 0.013);
  EXPECT_DOUBLE_EQ(r.inertia(1, 1), 0.014);
  EXPECT_DOUBLE_EQ(r.inertia(2, 2), 0.013);
  ASSERT_EQ(r.motors.size(), 4u);
  for (const auto& m : r.motors) {
    EXPECT_DOUBLE_EQ(std::abs(m.position.x()), 0.10);
    EXPECT_DOUBLE_EQ(m.time_constant_up, 0.025);
    EXPECT_DOUBLE_EQ(m.time_constant_down, 0.025);
    EXPECT_DOUBLE_EQ(m.max_thrust, 20.0);
    EXPECT_DOUBLE_EQ(m.torque_coefficient, 0.05);
  }
}

TEST(SimRobotConfig, CrazyflieAndHexaLoadAndCanHover) {
  const RobotConfig cf = load_robot_config(test::robot_path("crazyflie"));
  EXPECT_NEAR(cf.mass, 0.027, 1e-12);
  EXPECT_EQ(cf.motors.size(), 4u);
  const RobotConfig hx = load_robot_config(test::robot_path("hexa"));
  EXPECT_EQ(hx.motors.size(), 6u);
  int ccw = 0;
  for (const auto& m : hx.motors) ccw += m.direction > 0;
  EXPECT_EQ(ccw, 3);
  for (const RobotConfig* r : {&cf, &hx}) {
    const double c = hover_command(*r, 9.81);
    EXPECT_GT(c, 0.2);
    EXPECT_LT(c, 0.9);
  }
}

// Every error names the file and the key.
struct BadCase {
  const char* what;
  std::string from, to;  // regex replacement applied to x500.yaml
  std::string key;       // the key the message must name
};

class SimRobotConfigErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(SimRobotConfigErrors, NameFileAndKey) {
  const BadCase& c = GetParam();
  const std::string good = read_text(test::robot_path("x500"));
  const std::string bad = std::regex_replace(good, std::regex(c.from), c.to, std::regex_constants::format_first_only);
  ASSERT_NE(bad, good) << "the test's replacement did not apply: " << c.what;
  try {
    parse_robot_config(bad, "robots/bad.yaml");
    FAIL() << "no error for " << c.what;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "robots/bad.yaml");
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find("robots/bad.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SimRobotConfigErrors,
    ::testing::Values(
        BadCase{"missing mass", "mass: 1.656[^\n]*\n", "", "mass"},
        BadCase{"unknown key", "mass: 1.656", "mass: 1.656\nmas: 2.0", "mas"},
        BadCase{"zero mass", "mass: 1.656", "mass: 0.0", "mass"},
        BadCase{"negative mass", "mass: 1.656", "mass: -1.0", "mass"},
        BadCase{"mass not a number", "mass: 1.656", "mass: heavy", "mass"},
        BadCase{"inertia not positive definite", "\\[0.0, 0.0, 0.0246\\]", "[0.0, 0.0, -0.0246]", "inertia"},
        BadCase{"inertia not symmetric", "\\[\\[0.0139, 0.0, 0.0\\]", "[[0.0139, 0.001, 0.0]", "inertia"},
        BadCase{"inertia wrong shape", "\\[0.0, 0.0, 0.0246\\]", "[0.0, 0.0246]", "inertia[2]"},
        BadCase{"no motors", "motors:\n(  - [^\n]*\n)+", "motors: []\n", "motors"},
        BadCase{"motor missing axis", "axis: \\[0.0, 0.0, -1.0\\], ", "", "motors[0].axis"},
        BadCase{"motor axis not unit", "axis: \\[0.0, 0.0, -1.0\\]", "axis: [0.0, 0.0, -2.0]", "motors[0].axis"},
        BadCase{"motor bad direction", "direction: 1\\}", "direction: 2}", "motors[0].direction"},
        BadCase{"motor unknown key", "direction: 1\\}", "direction: 1, spin: 3}", "motors[0].spin"},
        BadCase{"motor override non-physical", "direction: 1\\}", "direction: 1, max_thrust: -5}",
                "motors[0].max_thrust"},
        BadCase{"missing motor model key", "  time_constant_up: 0.0125\n", "", "motor_model.time_constant_up"},
        BadCase{"zero time constant", "time_constant_down: 0.025", "time_constant_down: 0",
                "motor_model.time_constant_down"},
        BadCase{"thrust curve out of range", "thrust_curve_factor: 1.0", "thrust_curve_factor: 1.5",
                "motor_model.thrust_curve_factor"},
        BadCase{"negative drag", "linear: \\[0.10", "linear: [-0.10", "drag.linear"},
        BadCase{"missing gyro", "gyro: [^\n]*\n", "", "gyro"},
        BadCase{"zero gyro rate", "gyro: \\{rate_hz: 650.0", "gyro: {rate_hz: 0.0", "gyro.rate_hz"},
        BadCase{"negative latency", "latency_ms: 10.0", "latency_ms: -1", "estimate.latency_ms"},
        BadCase{"bad yaml", "mass: 1.656", "mass: [1.656", "(yaml)"}),
    [](const auto& info) {
      std::string n = info.param.what;
      for (auto& ch : n)
        if (!isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(SimRobotConfig, UnreadableFileNamesTheFile) {
  try {
    load_robot_config("/nonexistent/robot.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/robot.yaml");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml"), std::string::npos);
  }
}

TEST(SimThrustCurve, KnownValuesAndInverse) {
  // The simulator's curve is core/thrust_curve.h's, in double.
  using core::command_to_thrust_fraction, core::thrust_fraction_to_command;
  EXPECT_DOUBLE_EQ(command_to_thrust_fraction(0.5, 0.5), 0.375);  // 0.5*0.5 + 0.5*0.25
  EXPECT_DOUBLE_EQ(command_to_thrust_fraction(0.3, 0.0), 0.3);
  EXPECT_DOUBLE_EQ(command_to_thrust_fraction(0.3, 1.0), 0.09);
  EXPECT_DOUBLE_EQ(command_to_thrust_fraction(2.0, 0.5), 1.0);  // clamped
  EXPECT_DOUBLE_EQ(command_to_thrust_fraction(-1.0, 0.5), 0.0);
  for (double f : {0.0, 1e-12, 0.3, 0.5, 1.0})
    for (double c = 0; c <= 1.0; c += 0.05)
      EXPECT_NEAR(thrust_fraction_to_command(command_to_thrust_fraction(c, f), f), c, 1e-12) << f << " " << c;
  MotorConfig m;
  m.max_thrust = 20;
  m.thrust_curve_factor = 1.0;
  EXPECT_DOUBLE_EQ(thrust_to_command(m, 5.0), 0.5);   // 20 * 0.5^2 = 5 N
  EXPECT_DOUBLE_EQ(thrust_to_command(m, 30.0), 1.0);  // clamped, unlike PX4 issue #28417
  EXPECT_DOUBLE_EQ(thrust_to_command(m, -1.0), 0.0);
}

}  // namespace
}  // namespace nnfc::sim
