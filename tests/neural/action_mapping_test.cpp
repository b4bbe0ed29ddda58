// The policy's action spec (ThrustSpec) on the thrust curve, and the firmware's curve (core/thrust_curve.h,
// tested on its own in tests/fw/thrust_curve_test.cpp) in float against the simulator's motor model, which
// uses the same curve in double (sim/motor_model.h).
#include <gtest/gtest.h>

#include <cmath>

#include "modules/neural_control/action_mapping.h"
#include "sim/motor_model.h"

namespace nc = nnfc::neural_control;

TEST(NeuralActionMapping, ActionToThrustX500Spec) {
  const nc::ThrustSpec x500{0.f, 8.f};  // T = 4 (a + 1)
  EXPECT_FLOAT_EQ(nc::action_to_thrust(-1.f, x500), 0.f);
  EXPECT_FLOAT_EQ(nc::action_to_thrust(0.f, x500), 4.f);
  EXPECT_FLOAT_EQ(nc::action_to_thrust(0.5f, x500), 6.f);
  EXPECT_FLOAT_EQ(nc::action_to_thrust(1.f, x500), 8.f);
}

TEST(NeuralActionMapping, ActionsClippedToUnitRange) {
  const nc::ThrustSpec x500{0.f, 8.f};
  EXPECT_FLOAT_EQ(nc::action_to_thrust(1.7f, x500), 8.f);
  EXPECT_FLOAT_EQ(nc::action_to_thrust(-30.f, x500), 0.f);
  EXPECT_FLOAT_EQ(nc::action_to_thrust(INFINITY, x500), 8.f);
  const nc::ThrustSpec offset{1.f, 6.f};  // T = 2.5 (a + 1) + 1
  EXPECT_FLOAT_EQ(nc::action_to_thrust(-5.f, offset), 1.f);
  EXPECT_FLOAT_EQ(nc::action_to_thrust(0.f, offset), 3.5f);
}

TEST(NeuralActionMapping, FullActionOnAWeakerMotorIsCommandOne) {
  // PX4 issue #28417: PX4 gives 1.2251 at a = +1; here the command at a = +1 with a motor that makes
  // only 6 N is exactly 1.
  EXPECT_EQ(nnfc::core::thrust_to_command(nc::action_to_thrust(1.f, {0.f, 8.f}), 6.f, 0.f), 1.f);
}

namespace {
nnfc::sim::MotorConfig motor(double thrust_curve_factor) {
  nnfc::sim::MotorConfig m;
  m.max_thrust = 20;
  m.thrust_curve_factor = thrust_curve_factor;
  return m;
}
}  // namespace

TEST(NeuralActionMapping, MatchesSimulatorInverseAndRoundTrips) {
  for (double f : {0.0, 1e-4, 0.2, 0.5, 0.8, 1.0}) {
    for (int i = 0; i <= 200; ++i) {
      const double thrust = 20.0 * i / 200.0;
      const float c = nnfc::core::thrust_to_command(float(thrust), 20.f, float(f));
      EXPECT_NEAR(c, nnfc::sim::thrust_to_command(motor(f), thrust), 2e-6) << "f " << f << " T " << thrust;
      EXPECT_NEAR(nnfc::sim::command_to_thrust(motor(f), c), thrust, 2e-5 * 20) << "f " << f << " T " << thrust;
    }
  }
}
