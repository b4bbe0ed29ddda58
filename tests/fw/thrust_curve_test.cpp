// The one thrust curve (core/thrust_curve.h): action -> newtons, the THR_MDL_FAC curve and its inverse,
// against hand values, clamping, NaN, and the round trip command -> thrust fraction -> command.
#include <gtest/gtest.h>

#include <cmath>

#include "core/thrust_curve.h"

namespace core = nnfc::core;

TEST(ThrustCurve, ActionMapsToNewtonsAndClips) {
  EXPECT_FLOAT_EQ(core::action_to_thrust(-1.f, 0.f, 8.f), 0.f);
  EXPECT_FLOAT_EQ(core::action_to_thrust(0.f, 0.f, 8.f), 4.f);
  EXPECT_FLOAT_EQ(core::action_to_thrust(0.5f, 0.f, 8.f), 6.f);
  EXPECT_FLOAT_EQ(core::action_to_thrust(1.f, 0.f, 8.f), 8.f);
  EXPECT_FLOAT_EQ(core::action_to_thrust(3.f, 0.f, 8.f), 8.f);
  EXPECT_FLOAT_EQ(core::action_to_thrust(INFINITY, 0.f, 8.f), 8.f);
  EXPECT_FLOAT_EQ(core::action_to_thrust(-7.f, 1.f, 9.f), 1.f);
  EXPECT_FLOAT_EQ(core::action_to_thrust(0.5f, 1.f, 9.f), 7.f);
}

TEST(ThrustCurve, ForwardHandValuesAndClamp) {
  EXPECT_FLOAT_EQ(core::command_to_thrust_fraction(0.5f, 0.f), 0.5f);   // linear
  EXPECT_FLOAT_EQ(core::command_to_thrust_fraction(0.5f, 1.f), 0.25f);  // quadratic
  EXPECT_FLOAT_EQ(core::command_to_thrust_fraction(0.6f, 0.5f), 0.48f);
  EXPECT_EQ(core::command_to_thrust_fraction(1.7f, 0.5f), 1.f);
  EXPECT_EQ(core::command_to_thrust_fraction(-0.2f, 0.5f), 0.f);
}

TEST(ThrustCurve, InverseHandValues) {
  // f = 0: linear, exactly.
  EXPECT_EQ(core::thrust_to_command(5.f, 20.f, 0.f), 0.25f);
  // f = 1: thrust = c^2 T_max -> c = sqrt(5/20) = 0.5.
  EXPECT_FLOAT_EQ(core::thrust_to_command(5.f, 20.f, 1.f), 0.5f);
  // f = 0.5, c = 0.6: fraction 0.5*0.6 + 0.5*0.36 = 0.48 -> 9.6 N of 20.
  EXPECT_NEAR(core::thrust_to_command(9.6f, 20.f, 0.5f), 0.6f, 1e-6f);
  // X500 hover: 1.656 kg * 9.80665 / 4 = 4.06 N per motor, f = 1 -> sqrt(4.06 / 20) = 0.4506.
  EXPECT_NEAR(core::thrust_to_command(1.656f * 9.80665f / 4, 20.f, 1.f), 0.45056f, 1e-4f);
}

TEST(ThrustCurve, CommandsClampedToZeroOneAndNanIsZero) {
  for (float f : {0.f, 0.3f, 1.f}) {
    EXPECT_EQ(core::thrust_to_command(25.f, 20.f, f), 1.f);
    EXPECT_EQ(core::thrust_to_command(20.f, 20.f, f), 1.f);
    EXPECT_EQ(core::thrust_to_command(0.f, 20.f, f), 0.f);
    EXPECT_EQ(core::thrust_to_command(-3.f, 20.f, f), 0.f);
    EXPECT_EQ(core::thrust_fraction_to_command(1.5f, f), 1.f);
    EXPECT_EQ(core::thrust_fraction_to_command(-0.5f, f), 0.f);
    EXPECT_EQ(core::thrust_fraction_to_command(NAN, f), 0.f);  // a motor never gets NaN
    EXPECT_EQ(core::thrust_to_command(NAN, 20.f, f), 0.f);
  }
}

TEST(ThrustCurve, RoundTripsCommandToFractionAndBack) {
  for (float f : {0.f, 1e-4f, 0.2f, 0.3f, 0.5f, 0.8f, 1.f})
    for (int i = 0; i <= 100; ++i) {
      const float c = 0.01f * static_cast<float>(i);
      const float u = core::command_to_thrust_fraction(c, f);
      EXPECT_NEAR(core::thrust_fraction_to_command(u, f), c, 2e-6f) << "f " << f << " c " << c;
      EXPECT_NEAR(core::thrust_to_command(u * 20.f, 20.f, f), c, 2e-6f) << "f " << f << " c " << c;
    }
}
