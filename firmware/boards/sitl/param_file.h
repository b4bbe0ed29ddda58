// Per-robot parameter files (configs/params/<robot>.yaml): a flat YAML map NAME: value. Every name must
// exist and every value must be accepted by the store; otherwise std::runtime_error naming file and key.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/params.h"

namespace nnfc::sitl {

// Applies the file to `params`; returns the (name, value) pairs applied.
std::vector<std::pair<std::string, float>> load_param_file(const std::string& path, core::Params& params);
// Applies one "NAME=VALUE" override; `origin` names it in errors (e.g. "--param").
void apply_param_override(const std::string& assignment, core::Params& params, const std::string& origin);
void set_param_or_throw(core::Params& params, const std::string& name, float value, const std::string& where);
// configs/params/<robot name>.yaml beside the robot's configs/robots/ folder ("" if there is none).
std::string default_param_file(const std::string& robot_path, const std::string& robot_name);

}  // namespace nnfc::sitl
