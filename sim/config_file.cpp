#include "sim/config_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace nnfc::sim {

std::string read_config_file(const std::string& path, const std::string& what, bool allow_empty) {
  namespace fs = std::filesystem;
  auto fail = [&](const std::string& problem) { throw std::runtime_error(path + ": " + what + " file: " + problem); };
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail("does not exist");
  if (fs::is_directory(st)) fail("is a directory");
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(std::string("cannot open (") + std::strerror(errno) + ")");
  std::stringstream ss;
  ss << f.rdbuf();
  if (f.bad()) fail("read error");
  const std::string text = ss.str();
  if (!allow_empty && text.find_first_not_of(" \t\r\n") == std::string::npos) fail("is empty");
  return text;
}

}  // namespace nnfc::sim
