// Rigid-body physics against closed-form answers.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "sim/motor_model.h"
#include "sim/vehicle.h"
#include "sim_test_util.h"

namespace nnfc::sim {
namespace {

constexpr double g = kStandardGravity;

SimOptions air(double dt, Integrator integ = Integrator::kRk4) {
  SimOptions o;
  o.dt = dt;
  o.integrator = integ;
  o.ground = false;
  return o;
}

// Puts every motor at thrust[j] newtons with its rotor already at the matching speed (no lag transient).
template <typename T>
void hold_thrusts(VehicleT<T>& v, const std::vector<double>& thrust, typename VehicleT<T>::State& s) {
  for (int j = 0; j < v.motor_count(); ++j) {
    const MotorConfig& m = v.robot().motors[static_cast<size_t>(j)];
    v.set_thrust(j, static_cast<T>(thrust[static_cast<size_t>(j)]));
    s.rotor_speed[static_cast<size_t>(j)] =
        static_cast<T>(std::sqrt(thrust[static_cast<size_t>(j)] / thrust_coefficient(m)));
  }
  v.reset(s);
}

TEST(SimDynamics, HoverThrustHoldsWithinOneMillimetreForTenSeconds) {
  const RobotConfig r = test::ideal("x500");
  Vehicle v(r, air(0.001));
  Vehicle::State s;
  s.position = {1.0f, -2.0f, -5.0f};
  const double t_hover = r.mass * g / 4.0;
  hold_thrusts(v, std::vector<double>(4, t_hover), s);
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    v.step();
    worst = std::max(worst, static_cast<double>((v.state().position - s.position).norm()));
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_NEAR(v.time(), 10.0, 1e-9);
  EXPECT_LT(v.state().angular_velocity.norm(), 1e-5f);
}

TEST(SimDynamics, FreeFallFollowsHalfGTSquared) {
  const RobotConfig r = test::ideal("x500");
  for (Integrator integ : {Integrator::kRk4, Integrator::kSemiImplicitEuler}) {
    VehicleD v(r, air(0.002, integ));
    VehicleD::State s;
    s.position = {0, 0, -100};
    v.reset(s);
    for (int k = 1; k <= 1000; ++k) {
      v.step();
      const double t = k * 0.002;
      if (k % 100 == 0) {
        const double expect = -100 + 0.5 * g * t * t;
        // RK4 is exact for constant acceleration; semi-implicit Euler is off by g t dt / 2.
        const double tol = integ == Integrator::kRk4 ? 1e-9 : 0.5 * g * t * 0.002 + 1e-9;
        EXPECT_NEAR(v.state().position.z(), expect, tol) << t;
        EXPECT_NEAR(v.state().velocity.z(), g * t, 1e-9) << t;
      }
    }
    EXPECT_NEAR(v.state().position.x(), 0.0, 1e-12);
    EXPECT_LT(v.specific_force_body().norm(), 1e-9);  // an accelerometer in free fall reads zero
  }
}

TEST(SimDynamics, PureRollTorqueFromMotorsGivesIInverseTau) {
  const RobotConfig r = test::ideal("x500");
  VehicleD v(r, air(1e-5));
  VehicleD::State s;
  s.position = {0, 0, -10};
  const double T = 4.0, d = 0.5;
  // Left motors (2 rear-left, 3 front-left) push harder: +x (roll right) torque, pitch and yaw cancel.
  hold_thrusts(v, {T - d, T + d, T + d, T - d}, s);
  v.step();
  const Eigen::Vector3d alpha = v.state().angular_velocity / 1e-5;
  const double tau_x = 4 * 0.174 * d;
  EXPECT_NEAR(alpha.x(), tau_x / 0.0139, 1e-6 * tau_x / 0.0139);
  EXPECT_NEAR(alpha.y(), 0.0, 1e-9);
  EXPECT_NEAR(alpha.z(), 0.0, 1e-9);
}

TEST(SimDynamics, TorqueOnFullInertiaGivesIInverseTau) {
  RobotConfig r = test::ideal("x500");
  r.inertia << 0.02, 0.003, -0.002, 0.003, 0.03, 0.001, -0.002, 0.001, 0.04;
  VehicleD v(r, air(1e-5));
  VehicleD::State s;
  s.position = {0, 0, -10};
  v.reset(s);
  const Eigen::Vector3d tau(0.3, 0, 0);
  v.set_external_wrench(Eigen::Vector3d::Zero(), tau);
  v.step();
  const Eigen::Vector3d alpha = v.state().angular_velocity / 1e-5;
  const Eigen::Vector3d expect = r.inertia.inverse() * tau;
  EXPECT_LT((alpha - expect).norm(), 1e-6 * expect.norm()) << alpha.transpose() << " vs " << expect.transpose();
  EXPECT_NE(expect.y(), 0.0);
}

// direction +1 motors (PX4 quad-X 1 and 2, CCW seen from above) push the body about +z FRD: the nose
// turns clockwise seen from above (north -> east), the yaw angle grows.
TEST(SimDynamics, YawReactionTorqueSignFollowsSpinDirections) {
  const RobotConfig r = test::ideal("x500");
  VehicleD v(r, air(1e-4));
  VehicleD::State s;
  s.position = {0, 0, -10};
  const double T = 4.0, d = 0.4;
  hold_thrusts(v, {T + d, T + d, T - d, T - d}, s);
  v.step();
  const double alpha_z = v.state().angular_velocity.z() / 1e-4;
  EXPECT_NEAR(alpha_z, 4 * 0.025 * d / 0.0246, 1e-3 * 4 * 0.025 * d / 0.0246);
  EXPECT_NEAR(v.state().angular_velocity.x(), 0.0, 1e-9);
  EXPECT_NEAR(v.state().angular_velocity.y(), 0.0, 1e-9);
  for (int k = 0; k < 2000; ++k) v.step();
  const Eigen::Vector3d nose = v.state().attitude * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(nose.y(), std::sin(0.5 * alpha_z * 0.2 * 0.2), 2e-3);  // nose swung east
  // Opposite spin pair up: opposite sign.
  hold_thrusts(v, {T - d, T - d, T + d, T + d}, s);
  v.step();
  EXPECT_LT(v.state().angular_velocity.z(), 0.0);

  // Hexarotor: its counter-clockwise motors (2, 4, 5) up gives +z too.
  const RobotConfig h = test::ideal("hexa");
  VehicleD vh(h, air(1e-4));
  VehicleD::State sh;
  sh.position = {0, 0, -10};
  std::vector<double> th(6);
  for (int j = 0; j < 6; ++j) th[static_cast<size_t>(j)] = h.motors[static_cast<size_t>(j)].direction > 0 ? 4.0 : 3.0;
  hold_thrusts(vh, th, sh);
  vh.step();
  EXPECT_GT(vh.state().angular_velocity.z(), 0.0);
  EXPECT_NEAR(vh.state().angular_velocity.z() / 1e-4, 3 * 0.02 * 1.0 / 0.06, 1e-3);
}

// Tumbling vehicle under constant but unbalanced thrust: translation depends on the attitude history.
VehicleD::State tumble(double dt, double t_end, Integrator integ) {
  RobotConfig r = test::ideal("x500");
  VehicleD v(r, air(dt, integ));
  VehicleD::State s;
  s.position = {0, 0, -50};
  s.velocity = {1, -0.5, 0.2};
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  s.angular_velocity = {2.0, -3.0, 1.5};
  hold_thrusts(v, {3.0, 5.0, 4.5, 4.0}, s);
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int k = 0; k < n; ++k) v.step();
  return v.state();
}
double state_error(const VehicleD::State& a, const VehicleD::State& b) {
  return (a.position - b.position).norm() + (a.velocity - b.velocity).norm() +
         (a.angular_velocity - b.angular_velocity).norm() + (a.attitude.coeffs() - b.attitude.coeffs()).norm();
}

TEST(SimDynamics, Rk4ErrorFallsSixteenfoldWhenTheStepHalves) {
  const VehicleD::State ref = tumble(0.01 / 64, 1.0, Integrator::kRk4);
  const double e1 = state_error(tumble(0.02, 1.0, Integrator::kRk4), ref);
  const double e2 = state_error(tumble(0.01, 1.0, Integrator::kRk4), ref);
  const double e3 = state_error(tumble(0.005, 1.0, Integrator::kRk4), ref);
  EXPECT_GT(e1 / e2, 12.0) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 20.0) << e1 << " " << e2;
  EXPECT_GT(e2 / e3, 12.0) << e2 << " " << e3;
  EXPECT_LT(e2 / e3, 20.0) << e2 << " " << e3;
}

TEST(SimDynamics, SemiImplicitEulerIsFirstOrder) {
  const VehicleD::State ref = tumble(0.01 / 64, 1.0, Integrator::kRk4);
  const double e1 = state_error(tumble(0.002, 1.0, Integrator::kSemiImplicitEuler), ref);
  const double e2 = state_error(tumble(0.001, 1.0, Integrator::kSemiImplicitEuler), ref);
  EXPECT_GT(e1 / e2, 1.7) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 2.3) << e1 << " " << e2;
}

TEST(SimDynamics, TorqueFreeRotationConservesEnergyAndAngularMomentum) {
  RobotConfig r = test::ideal("x500");
  r.inertia << 0.01, 0.001, 0, 0.001, 0.02, 0.002, 0, 0.002, 0.03;  // asymmetric, not diagonal
  VehicleD v(r, air(0.001));
  VehicleD::State s;
  s.position = {0, 0, -100};
  s.angular_velocity = {1.0, 2.0, 3.0};
  v.reset(s);  // motors off
  auto energy = [&](const VehicleD::State& x) { return 0.5 * x.angular_velocity.dot(r.inertia * x.angular_velocity); };
  auto momentum = [&](const VehicleD::State& x) -> Eigen::Vector3d {
    return x.attitude * (r.inertia * x.angular_velocity);
  };
  const double e0 = energy(s);
  const Eigen::Vector3d l0 = momentum(s);
  double worst_e = 0, worst_l = 0;
  for (int k = 0; k < 10000; ++k) {
    v.step();
    worst_e = std::max(worst_e, std::abs(energy(v.state()) - e0) / e0);
    worst_l = std::max(worst_l, (momentum(v.state()) - l0).norm() / l0.norm());
  }
  EXPECT_LT(worst_e, 1e-7);
  EXPECT_LT(worst_l, 1e-7);
  // It really tumbled (the body rates changed a lot), so the conservation is not trivial.
  EXPECT_GT((v.state().angular_velocity - s.angular_velocity).norm(), 0.5);
}

TEST(SimDynamics, SpecificForceInHoverIsMinusGAlongBodyZ) {
  const RobotConfig r = test::ideal("x500");
  VehicleD v(r, air(0.001));
  VehicleD::State s;
  s.position = {0, 0, -5};
  hold_thrusts(v, std::vector<double>(4, r.mass * g / 4), s);
  for (int k = 0; k < 10; ++k) v.step();
  EXPECT_LT((v.specific_force_body() - Eigen::Vector3d(0, 0, -g)).norm(), 1e-6);
}

TEST(SimDynamics, LinearDragOpposesBodyVelocity) {
  RobotConfig r = test::ideal("x500");
  r.drag_linear = {0.3, 0.3, 0.5};
  SimOptions o = air(0.001);
  o.gravity = 0;
  VehicleD v(r, o);
  VehicleD::State s;
  s.velocity = {2.0, 0, 0};
  v.reset(s);
  v.step();
  EXPECT_NEAR(v.acceleration().x(), -0.3 * 2.0 / r.mass, 1e-3);
  EXPECT_NEAR(v.acceleration().y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace nnfc::sim
