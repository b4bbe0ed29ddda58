// Per-robot parameter files (configs/params/<robot>.yaml): a flat YAML map NAME: value. Every name must
// exist and every value must be accepted by the store; otherwise std::runtime_error naming file and key.
// The parameters that describe the vehicle (THR_MDL_FAC, IMU_GYRO_RATEMAX) come from the robot file
// (vehicle_params(), applied by the Sitl): a parameter file tunes only, and one that contradicts the robot
// on a vehicle parameter is an error naming both files.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/params.h"
#include "sim/robot_config.h"

namespace nnfc::sitl {

// A firmware parameter whose value the robot file gives, and where in the robot file it is.
struct VehicleParam {
  std::string name;  // e.g. THR_MDL_FAC
  float value = 0;
  std::string robot_key;  // e.g. motor_model.thrust_curve_factor
};
// The vehicle parameters of `robot`; throws if the robot cannot be described by them (e.g. motors with
// different thrust curves: the firmware has one THR_MDL_FAC).
std::vector<VehicleParam> vehicle_params(const sim::RobotConfig& robot);
// Sets them in `params` (those `params` has); throws naming the robot file if the store refuses one.
void apply_vehicle_params(const sim::RobotConfig& robot, core::Params& params);

// Applies the file to `params`; returns the (name, value) pairs applied. With `robot`, a vehicle
// parameter in the file must equal the robot's value, else std::runtime_error naming both files.
std::vector<std::pair<std::string, float>> load_param_file(const std::string& path, core::Params& params,
                                                           const sim::RobotConfig* robot = nullptr);
// Applies one "NAME=VALUE" override; `origin` names it in errors (e.g. "--param").
void apply_param_override(const std::string& assignment, core::Params& params, const std::string& origin);
void set_param_or_throw(core::Params& params, const std::string& name, float value, const std::string& where);
// configs/params/<robot name>.yaml beside the robot's configs/robots/ folder ("" if there is none).
std::string default_param_file(const std::string& robot_path, const std::string& robot_name);

}  // namespace nnfc::sitl
