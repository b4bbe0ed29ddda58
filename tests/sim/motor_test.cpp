// Motor model: first-order lag of rotor speed with separate up/down constants, thrust k w^2.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/motor_model.h"
#include "sim/vehicle.h"
#include "sim_test_util.h"

namespace nnfc::sim {
namespace {

constexpr double kOneTau = 0.6321205588285577;  // 1 - 1/e

SimOptions air(double dt, Integrator integ) {
  SimOptions o;
  o.dt = dt;
  o.integrator = integ;
  o.ground = false;
  return o;
}

class SimMotorLag : public ::testing::TestWithParam<std::tuple<const char*, Integrator>> {};

TEST_P(SimMotorLag, EachMotorReaches63PercentAtItsUpAndDownTimeConstant) {
  const RobotConfig r = test::ideal(std::get<0>(GetParam()));
  const double dt = 0.0005;
  for (double scale : {1.0, 2.0}) {
    Vehicle v(r, air(dt, std::get<1>(GetParam())));
    ParamScales ps;
    ps.motor_time_constant = scale;
    v.set_scales(ps);
    Vehicle::State s;
    s.position = {0, 0, -100};
    v.reset(s);
    // Up: step from standstill to full command.
    for (int j = 0; j < v.motor_count(); ++j) v.set_command(j, 1.0f);
    const double tau_up = r.motors[0].time_constant_up * scale;
    const int n_up = static_cast<int>(std::lround(tau_up / dt));
    for (int k = 0; k < n_up; ++k) v.step();
    for (int j = 0; j < v.motor_count(); ++j) {
      const double w = v.state().rotor_speed[static_cast<size_t>(j)] / r.motors[static_cast<size_t>(j)].max_rotor_speed;
      EXPECT_NEAR(w, kOneTau, 1e-4) << "motor " << j + 1 << " up, scale " << scale;
    }
    // Down: from full speed to zero command.
    for (int j = 0; j < v.motor_count(); ++j)
      s.rotor_speed[static_cast<size_t>(j)] = static_cast<float>(r.motors[static_cast<size_t>(j)].max_rotor_speed);
    v.reset(s);
    for (int j = 0; j < v.motor_count(); ++j) v.set_command(j, 0.0f);
    const double tau_down = r.motors[0].time_constant_down * scale;
    const int n_down = static_cast<int>(std::lround(tau_down / dt));
    for (int k = 0; k < n_down; ++k) v.step();
    for (int j = 0; j < v.motor_count(); ++j) {
      const double w = v.state().rotor_speed[static_cast<size_t>(j)] / r.motors[static_cast<size_t>(j)].max_rotor_speed;
      EXPECT_NEAR(w, 1 - kOneTau, 1e-4) << "motor " << j + 1 << " down, scale " << scale;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, SimMotorLag,
                         ::testing::Combine(::testing::Values("x500", "lmf", "crazyflie", "hexa"),
                                            ::testing::Values(Integrator::kRk4, Integrator::kSemiImplicitEuler)));

TEST(SimMotor, FullSpeedGivesMaxThrustAndScaledCoefficientScalesIt) {
  const RobotConfig r = test::ideal("x500");
  SimOptions o = air(0.001, Integrator::kRk4);
  o.gravity = 0;
  for (double kscale : {1.0, 0.8}) {
    VehicleD v(r, o);
    ParamScales ps;
    ps.thrust_coefficient = kscale;
    v.set_scales(ps);
    VehicleD::State s;
    for (int j = 0; j < 4; ++j) s.rotor_speed[static_cast<size_t>(j)] = 1530.0;
    v.reset(s);
    for (int j = 0; j < 4; ++j) v.set_command(j, 1.0);
    v.step();
    // 4 x 20 N up (NED -z), times the coefficient scale.
    EXPECT_NEAR(v.acceleration().z(), -4 * 20.0 * kscale / r.mass, 1e-9);
  }
}

TEST(SimMotor, CommandFollowsThrustCurve) {
  // Hexa has thrust_curve_factor 0.5: command 0.5 -> 0.375 of max thrust once settled.
  const RobotConfig r = test::ideal("hexa");
  SimOptions o = air(0.001, Integrator::kRk4);
  o.gravity = 0;
  VehicleD v(r, o);
  VehicleD::State s;
  v.reset(s);
  for (int j = 0; j < 6; ++j) v.set_command(j, 0.5);
  for (int k = 0; k < 1000; ++k) v.step();  // 1 s >> time constants
  const double w = v.state().rotor_speed[0];
  const double thrust = thrust_coefficient(r.motors[0]) * w * w;
  EXPECT_NEAR(thrust, 0.375 * 15.0, 1e-6);
  // Commands outside [0, 1] are clamped; NaN is treated as 0.
  BatchD b(r, 1, o);
  b.set_command(0, 0, 1.7);
  b.set_command(0, 1, -0.3);
  b.set_command(0, 2, std::nan(""));
  EXPECT_DOUBLE_EQ(b.command(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(b.command(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(b.command(0, 2), 0.0);
}

TEST(SimMotor, SetThrustUsesTheNominalInverseCurve) {
  const RobotConfig r = test::ideal("hexa");
  BatchD b(r, 1, SimOptions{});
  b.set_thrust(0, 2, 5.625);  // 0.375 * 15 N
  EXPECT_NEAR(b.command(0, 2), 0.5, 1e-12);
  b.set_thrust(0, 2, 100.0);
  EXPECT_DOUBLE_EQ(b.command(0, 2), 1.0);
}

}  // namespace
}  // namespace nnfc::sim
