// Action -> thrust (N) -> normalized command, with clipping and the thrust curve, against hand values and
// against the simulator's own inverse thrust curve.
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

TEST(NeuralActionMapping, ThrustCurveInverseHandValues) {
  // f = 0: linear.
  EXPECT_FLOAT_EQ(nc::thrust_to_command(5.f, 20.f, 0.f), 0.25f);
  // f = 1: thrust = c^2 T_max -> c = sqrt(5/20) = 0.5.
  EXPECT_FLOAT_EQ(nc::thrust_to_command(5.f, 20.f, 1.f), 0.5f);
  // f = 0.5, c = 0.6: fraction 0.5*0.6 + 0.5*0.36 = 0.48 -> 9.6 N of 20.
  EXPECT_NEAR(nc::thrust_to_command(9.6f, 20.f, 0.5f), 0.6f, 1e-6f);
  // X500 hover: 1.656 kg * 9.80665 / 4 = 4.06 N per motor, f = 1 -> sqrt(4.06 / 20) = 0.4506.
  EXPECT_NEAR(nc::thrust_to_command(1.656f * 9.80665f / 4, 20.f, 1.f), 0.45056f, 1e-4f);
}

TEST(NeuralActionMapping, CommandsClampedToZeroOne) {
  for (float f : {0.f, 0.3f, 1.f}) {
    EXPECT_EQ(nc::thrust_to_command(25.f, 20.f, f), 1.f);
    EXPECT_EQ(nc::thrust_to_command(20.f, 20.f, f), 1.f);
    EXPECT_EQ(nc::thrust_to_command(0.f, 20.f, f), 0.f);
    EXPECT_EQ(nc::thrust_to_command(-3.f, 20.f, f), 0.f);
  }
  // PX4 issue #28417: PX4 gives 1.2251 at a = +1; here the command at a = +1 with a motor that makes
  // only 6 N is exactly 1.
  EXPECT_EQ(nc::thrust_to_command(nc::action_to_thrust(1.f, {0.f, 8.f}), 6.f, 0.f), 1.f);
}

TEST(NeuralActionMapping, MatchesSimulatorInverseAndRoundTrips) {
  for (double f : {0.0, 1e-4, 0.2, 0.5, 0.8, 1.0}) {
    for (int i = 0; i <= 200; ++i) {
      const double thrust = 20.0 * i / 200.0;
      const float c = nc::thrust_to_command(float(thrust), 20.f, float(f));
      EXPECT_NEAR(c, nnfc::sim::inverse_thrust_curve(f, thrust / 20.0), 2e-6) << "f " << f << " T " << thrust;
      EXPECT_NEAR(nnfc::sim::thrust_curve(f, c) * 20.0, thrust, 2e-5 * 20) << "f " << f << " T " << thrust;
    }
  }
}
