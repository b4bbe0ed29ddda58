// Reading a configuration file (robot, task, parameters, mission) with errors that name the file and
// say what is wrong with it, instead of a stream error or a silently empty config.
#pragma once
#include <string>

namespace nnfc::sim {

// The whole file as text. Throws std::runtime_error "<path>: <what> file: <problem>" when the path does
// not exist, is a directory, cannot be read, or (allow_empty false) holds nothing but whitespace.
std::string read_config_file(const std::string& path, const std::string& what, bool allow_empty = false);

}  // namespace nnfc::sim
