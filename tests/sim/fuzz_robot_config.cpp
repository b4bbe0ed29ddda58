// libFuzzer: any bytes given to the robot config parser give a config or a ConfigError, nothing else.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sim/robot_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    nnfc::sim::parse_robot_config(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const nnfc::sim::ConfigError&) {
  }
  return 0;  // any other exception escapes and libFuzzer reports it
}
