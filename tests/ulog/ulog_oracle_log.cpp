// Writes the sample flight log and the expectation that tests/oracles/ulog_check.js checks it against
// with @foxglove/ulog. Usage: ulog_oracle_log OUT_DIR  (writes OUT_DIR/flight.ulg, OUT_DIR/flight.json)
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include "sample_flight.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    const std::string dir = argv[1];
    const auto f = nnfc::test::write_sample_flight(3.0);
    std::ofstream(dir + "/flight.ulg", std::ios::binary).write(reinterpret_cast<const char*>(f.bytes.data()),
                                                              static_cast<std::streamsize>(f.bytes.size()));
    std::ofstream(dir + "/flight.json") << nnfc::test::expectation_json(f, dir + "/flight.ulg", 7);
    std::printf("wrote %s/flight.ulg (%zu bytes) and flight.json\n", dir.c_str(), f.bytes.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ulog_oracle_log: %s\n", e.what());
    return 1;
  }
  return 0;
}
