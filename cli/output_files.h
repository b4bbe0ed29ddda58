// The commands' output files: the folder of each is made before it is written (`nnfc fly -o runs/fly`
// writes runs/fly.csv, runs/fly.ulg and runs/fly.png).
#pragma once
#include <filesystem>
#include <string>

namespace nnfc::cli {

// Creates the folder that will hold `path` (nothing to do for a bare file name).
inline void make_parent(const std::string& path) {
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
}

}  // namespace nnfc::cli
