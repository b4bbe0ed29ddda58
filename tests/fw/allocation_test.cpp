// Control allocation on the x500 (quad-X) and the hexarotor: the pseudo-inverse reproduces any feasible
// wrench exactly; under saturation roll and pitch are kept and yaw gives way; the thrust curve inverts.
// The achieved wrench is recomputed here from the robot config's geometry (sim's convention), not taken
// from the allocator.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "modules/mc_control/control_allocation.h"
#include "sim/robot_config.h"
#include "sitl/sitl.h"

namespace nnfc {
namespace {

sim::RobotConfig robot(const char* name) {
  return sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/" + name + ".yaml");
}

struct Wrench {
  Eigen::Vector3d torque;
  double thrust;
};

// Body torque and upward thrust of per-motor thrusts, by the simulator's definition of the robot.
Wrench wrench_of(const sim::RobotConfig& r, const float* thrust) {
  Wrench w{Eigen::Vector3d::Zero(), 0};
  for (size_t j = 0; j < r.motors.size(); ++j) {
    const auto& m = r.motors[j];
    Eigen::Vector3d f = m.axis * thrust[j];
    w.torque += m.position.cross(f) - m.direction * m.torque_coefficient * f;
    w.thrust += -f.z();
  }
  return w;
}

class Allocation : public ::testing::TestWithParam<const char*> {};

TEST_P(Allocation, ExactInverseWhenUnsaturated) {
  const auto r = robot(GetParam());
  mc_control::ControlAllocation ca;
  ASSERT_TRUE(ca.configure(sitl::airframe_from_robot(r)));
  const double hover = r.mass * 9.80665;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  // Small torques around hover: well inside the motor limits.
  double arm = r.motors[0].position.head<2>().norm();
  for (int k = 0; k < 50; ++k) {
    core::Vec3 tau{0.05f * u(rng) * float(hover * arm), 0.05f * u(rng) * float(hover * arm),
                   0.02f * u(rng) * float(hover * r.motors[0].torque_coefficient)};
    float thrust = float(hover * (1.0 + 0.2 * u(rng)));
    auto res = ca.allocate(tau, thrust, 0.f);
    Wrench w = wrench_of(r, res.thrust);
    const double tol = 1e-4 * hover * arm;
    EXPECT_NEAR(w.torque.x(), tau.x, tol);
    EXPECT_NEAR(w.torque.y(), tau.y, tol);
    EXPECT_NEAR(w.torque.z(), tau.z, tol);
    EXPECT_NEAR(w.thrust, thrust, 1e-4 * hover);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(res.saturation[i], 0);
  }
}

TEST_P(Allocation, RollPitchKeptYawGivesWayWhenSaturated) {
  const auto r = robot(GetParam());
  mc_control::ControlAllocation ca;
  ASSERT_TRUE(ca.configure(sitl::airframe_from_robot(r)));
  const double hover = r.mass * 9.80665;
  const double arm = r.motors[0].position.head<2>().norm();
  // Roll and pitch at 30% of what hover thrust allows, plus far more yaw than the motors can give.
  core::Vec3 tau{float(0.3 * hover * arm / 2), float(-0.2 * hover * arm / 2),
                 float(5.0 * hover * r.motors[0].torque_coefficient)};
  auto res = ca.allocate(tau, float(hover), 0.f);
  Wrench w = wrench_of(r, res.thrust);
  EXPECT_NEAR(w.torque.x(), tau.x, 1e-3 * hover * arm);
  EXPECT_NEAR(w.torque.y(), tau.y, 1e-3 * hover * arm);
  EXPECT_GT(w.torque.z(), 0.0);  // yaw reduced, never reversed
  EXPECT_LT(w.torque.z(), tau.z * 0.5);
  EXPECT_EQ(res.saturation[2], 1);  // the rate loop is told yaw fell short
  for (size_t j = 0; j < r.motors.size(); ++j) {
    EXPECT_GE(res.thrust[j], 0.f);
    EXPECT_LE(res.thrust[j], r.motors[j].max_thrust + 1e-4);
  }
}

TEST_P(Allocation, RollKeptAtFullThrustByGivingUpCollective) {
  const auto r = robot(GetParam());
  mc_control::ControlAllocation ca;
  ASSERT_TRUE(ca.configure(sitl::airframe_from_robot(r)));
  const double arm = r.motors[0].position.head<2>().norm();
  const double tmax = ca.max_total_thrust();
  core::Vec3 tau{float(0.1 * tmax * arm / 2), 0.f, 0.f};
  auto res = ca.allocate(tau, float(tmax), 0.f);  // all thrust and roll: impossible together
  Wrench w = wrench_of(r, res.thrust);
  EXPECT_NEAR(w.torque.x(), tau.x, 1e-3 * tmax * arm);
  EXPECT_LT(w.thrust, tmax);
  EXPECT_GT(w.thrust, 0.8 * tmax);
}

INSTANTIATE_TEST_SUITE_P(Robots, Allocation, ::testing::Values("x500", "hexa", "lmf", "crazyflie"));

TEST(Allocation, RejectsGeometryWithoutYawAuthority) {
  core::Airframe a;
  a.num_motors = 4;
  const float p[4][2] = {{1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  for (int j = 0; j < 4; ++j) a.motors[j] = {{p[j][0], p[j][1], 0}, {0, 0, -1}, 0.f, 10.f};  // km = 0 everywhere
  mc_control::ControlAllocation ca;
  EXPECT_FALSE(ca.configure(a));
}

}  // namespace
}  // namespace nnfc
