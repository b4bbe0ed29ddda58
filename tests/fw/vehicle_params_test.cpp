// The vehicle's own firmware parameters come from the robot file (THR_MDL_FAC from the motors' thrust
// curve, HTE_MOT_TAU from their time constants, IMU_GYRO_RATEMAX from the gyro rate); a parameter file that contradicts
// them is refused with a message naming both files, one that agrees or only tunes is applied.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sitl/param_file.h"
#include "sitl/sitl.h"

namespace nnfc {
namespace {

std::string source(const std::string& rel) { return std::string(NNFC_SOURCE_DIR) + "/" + rel; }

float param(sitl::Sitl& s, const char* name) { return s.params().get(s.params().find(name)); }

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(VehicleParams, ComeFromTheRobotFile) {
  const auto x500 = sim::load_robot_config(source("configs/robots/x500.yaml"));
  sitl::Sitl a(x500);
  EXPECT_EQ(param(a, "THR_MDL_FAC"), 1.f);  // the store's default is 0
  EXPECT_EQ(param(a, "IMU_GYRO_RATEMAX"), 650.f);
  // The mean of the rise and fall time constants (12.5 and 25 ms); the store's default is 20 ms.
  EXPECT_FLOAT_EQ(param(a, "HTE_MOT_TAU"), 0.01875f);
  const auto hexa = sim::load_robot_config(source("configs/robots/hexa.yaml"));
  sitl::Sitl b(hexa);
  EXPECT_EQ(param(b, "THR_MDL_FAC"), 0.5f);
  EXPECT_EQ(param(b, "IMU_GYRO_RATEMAX"), 500.f);
}

TEST(VehicleParams, ContradictionNamesBothFiles) {
  const auto robot = sim::load_robot_config(source("configs/robots/x500.yaml"));
  sitl::Sitl s(robot);
  const std::string file = write_temp("nnfc_vehicle_params_contradiction.yaml", "THR_MDL_FAC: 0.5\n");
  try {
    sitl::load_param_file(file, s.params(), &robot);
    FAIL() << "a parameter file contradicting the robot was accepted";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file), std::string::npos) << m;
    EXPECT_NE(m.find(robot.source), std::string::npos) << m;
    EXPECT_NE(m.find("thrust_curve_factor"), std::string::npos) << m;
  }
  EXPECT_EQ(param(s, "THR_MDL_FAC"), 1.f);  // unchanged
  const std::string rate = write_temp("nnfc_vehicle_params_rate.yaml", "IMU_GYRO_RATEMAX: 500\n");
  EXPECT_THROW(sitl::load_param_file(rate, s.params(), &robot), std::runtime_error);
  std::remove(file.c_str());
  std::remove(rate.c_str());
}

TEST(VehicleParams, AgreeingValuesAndTuningAreApplied) {
  const auto robot = sim::load_robot_config(source("configs/robots/x500.yaml"));
  sitl::Sitl s(robot);
  const std::string file = write_temp("nnfc_vehicle_params_ok.yaml", "THR_MDL_FAC: 1.0\nMPC_XY_P: 1.5\n");
  const auto applied = sitl::load_param_file(file, s.params(), &robot);
  EXPECT_EQ(applied.size(), 2u);
  EXPECT_EQ(param(s, "MPC_XY_P"), 1.5f);
  std::remove(file.c_str());
  // Every shipped parameter file agrees with its robot.
  for (const char* name : {"x500", "lmf", "hexa", "crazyflie"}) {
    const auto r = sim::load_robot_config(source(std::string("configs/robots/") + name + ".yaml"));
    sitl::Sitl t(r);
    EXPECT_NO_THROW(sitl::load_param_file(source(std::string("configs/params/") + name + ".yaml"), t.params(), &r))
        << name;
  }
}

TEST(VehicleParams, MotorsWithDifferentThrustCurvesAreRefused) {
  auto robot = sim::load_robot_config(source("configs/robots/x500.yaml"));
  robot.motors[2].thrust_curve_factor = 0.3;
  EXPECT_THROW(sitl::vehicle_params(robot), std::runtime_error);
}

}  // namespace
}  // namespace nnfc
