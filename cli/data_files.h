// Where the default robot, parameter, task and mission files and the shipped models are found, so that
// `nnfc` works from any folder: beside an installed executable (<prefix>/bin/nnfc reads
// <prefix>/share/nnfc/, as `cmake --install` lays it out), else the source tree it was built from. Paths
// the user gives are taken as given (relative to the current directory); only defaults come from here.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace nnfc::cli {

// The folder holding configs/ and models/: <exe>/../share/nnfc if it has configs/, else the source tree.
inline std::filesystem::path data_dir() {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      const fs::path share = exe.parent_path().parent_path() / "share" / "nnfc";
      if (fs::is_directory(share / "configs", ec)) return share;
    }
    return fs::path(NNFC_SOURCE_DIR);
  }();
  return dir;
}

// A shipped file by its path under the data folder (e.g. "configs/robots/x500.yaml").
inline std::string data_file(const std::string& relative) { return (data_dir() / relative).string(); }

}  // namespace nnfc::cli
