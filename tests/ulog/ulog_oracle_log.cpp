// Writes the sample flight log and the expectation that tests/oracles/ulog_check.js checks it against
// with @foxglove/ulog. Usage: ulog_oracle_log OUT_DIR  (writes flight.ulg/.json: the writer
// driven directly, and logger.ulg/.json: the logger module on the middleware)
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
    std::ofstream(dir + "/flight.ulg", std::ios::binary)
        .write(reinterpret_cast<const char*>(f.bytes.data()), static_cast<std::streamsize>(f.bytes.size()));
    std::ofstream(dir + "/flight.json") << nnfc::test::expectation_json(f, dir + "/flight.ulg", 7);
    std::printf("wrote %s/flight.ulg (%zu bytes) and flight.json\n", dir.c_str(), f.bytes.size());
    // The logger module's own log of a similar flight.
    const auto m = nnfc::test::run_logger_module(2.0);
    std::ofstream(dir + "/logger.ulg", std::ios::binary)
        .write(reinterpret_cast<const char*>(m.bytes.data()), static_cast<std::streamsize>(m.bytes.size()));
    std::ofstream(dir + "/logger.json") << nnfc::test::expectation_json(m, dir + "/logger.ulg", 5);
    std::printf("wrote %s/logger.ulg (%zu bytes) and logger.json\n", dir.c_str(), m.bytes.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ulog_oracle_log: %s\n", e.what());
    return 1;
  }
  return 0;
}
