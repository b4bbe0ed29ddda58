// The SITL battery model (sim/battery.h): the LiPo curve, the load's current from momentum theory, the
// sag under load, and the charge drawn.
#include "sim/battery.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/motor_model.h"
#include "sim/robot_config.h"

namespace nnfc::sim {
namespace {

TEST(Battery, CellCurveEndsAndRisesWithCharge) {
  EXPECT_DOUBLE_EQ(BatteryModel::open_circuit_cell_voltage(1.0), 4.20);
  EXPECT_DOUBLE_EQ(BatteryModel::open_circuit_cell_voltage(0.0), 3.27);
  EXPECT_DOUBLE_EQ(BatteryModel::open_circuit_cell_voltage(0.5), 3.82);
  EXPECT_DOUBLE_EQ(BatteryModel::open_circuit_cell_voltage(0.55), (3.82 + 3.87) / 2);
  EXPECT_DOUBLE_EQ(BatteryModel::open_circuit_cell_voltage(2.0), 4.20) << "clamped";
  for (double s = 0.01; s <= 1.0; s += 0.01)
    EXPECT_GT(BatteryModel::open_circuit_cell_voltage(s), BatteryModel::open_circuit_cell_voltage(s - 0.01)) << s;
}

TEST(Battery, IdleDrawsTheAvionicsAtFullVoltage) {
  BatteryModel b;
  EXPECT_DOUBLE_EQ(b.current(), 0.5);
  EXPECT_NEAR(b.voltage(), 4 * 4.2 - 0.5 * 0.015, 1e-9);
  EXPECT_NEAR(b.cell_voltage(), b.voltage() / 4, 1e-12);
  EXPECT_DOUBLE_EQ(b.charge(), 1.0);
}

// The x500 in hover: m g / 4 per motor, P = T^1.5 / (sqrt(2 rho A) eta) each (10-inch propellers,
// eta 0.5): about 46 W a motor, 11.6 A from a full 4S pack; the pack sags by I R; the charge drawn is I t.
TEST(Battery, X500HoverCurrentAndDischarge) {
  const RobotConfig robot = load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/x500.yaml");
  const double t = hover_thrust_per_motor(robot, 9.80665);
  const double area = M_PI * 0.127 * 0.127;
  BatteryModel b;
  const double p = std::pow(t, 1.5) / (std::sqrt(2 * 1.225 * area) * 0.5);
  EXPECT_NEAR(b.motor_power(t), p, 1e-9);
  EXPECT_NEAR(p, 46, 2);
  const std::vector<double> hover(4, t);
  b.step(0.01, hover);
  const double v = b.voltage(), i = b.current();
  EXPECT_NEAR((i - 0.5) * v, 4 * p, 0.5) << "the motors get their power";
  EXPECT_NEAR(i, 11.6, 0.3);
  EXPECT_NEAR(v, 16.8 - i * 0.015, 0.01);
  // One minute of hover: I t drawn, the state of charge down by that over 5000 mAh.
  for (int k = 1; k < 6000; ++k) b.step(0.01, hover);
  EXPECT_NEAR(b.discharged_mah(), i * 60 / 3.6, 2.0);
  EXPECT_NEAR(b.charge(), 1 - b.discharged_mah() / 5000, 1e-9);
  EXPECT_LT(b.voltage(), v) << "the open-circuit voltage falls with the charge";
  EXPECT_DOUBLE_EQ(b.motor_power(0), 0);
}

TEST(Battery, EmptyPackStaysAtZeroCharge) {
  BatteryConfig c;
  c.initial_charge = 0.001;
  BatteryModel b(c);
  for (int k = 0; k < 1000; ++k) b.step(0.1, std::vector<double>(4, 8.0));
  EXPECT_EQ(b.charge(), 0.0);
  EXPECT_GT(b.voltage(), 0);
  EXPECT_NEAR(BatteryModel::open_circuit_cell_voltage(b.charge()), 3.27, 1e-12);
}

}  // namespace
}  // namespace nnfc::sim
