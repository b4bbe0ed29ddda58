// A deterministic flight-like log written with the firmware ULog writer: the seven topics nnfc logs at
// their rates (as the flight stack's own msg structs), two instances of actuator_motors, info, multi-info,
// parameters and a change in flight, logged strings, a sync and a dropout. What went in is kept beside
// the bytes, so tests can compare what a reader gets back (ours, and @foxglove/ulog via ulog_check.js).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/msg_format.h"

namespace nnfc::test {

struct LoggedTopic {
  const core::MessageFormat* format;
  uint8_t multi_id;
  uint16_t msg_id;
  std::vector<std::vector<uint8_t>> messages;  // each the whole struct as published
};

struct SampleFlight {
  uint64_t start_us = 0;
  std::vector<uint8_t> bytes;  // the .ulg file
  std::vector<LoggedTopic> topics;
  std::vector<std::pair<std::string, std::string>> info_strings;
  std::vector<std::pair<std::string, int32_t>> int_params;
  std::vector<std::pair<std::string, float>> float_params;
  std::vector<std::string> multi_pieces;  // info_multi "boot_console_output"
  struct Str {
    uint8_t level;  // 0..7
    uint64_t timestamp;
    std::string text;
  };
  std::vector<Str> strings;
  std::vector<uint16_t> dropouts_ms;
  std::string changed_param = "NN_ENABLE";
  int32_t changed_value = 1;
  size_t parameter_changes = 1;
  bool has_ver_sw_release = true;  // info "ver_sw_release" = 0x01020304
};

// `seconds` of flight; the neural mode is on from 1/3 to 2/3 of it.
SampleFlight write_sample_flight(double seconds);

// The same kind of flight through the logger module on the real middleware (topics published as a
// board does, the module deciding what goes in the log); what was published is kept as above.
SampleFlight run_logger_module(double seconds);

// JSON that tests/oracles/ulog_check.js checks a .ulg against: header, info, parameters, topics with
// counts and sampled values (every `stride`-th message plus the last), logged strings, dropouts.
std::string expectation_json(const SampleFlight& f, const std::string& ulg_path, size_t stride);

// A field's value in a struct's bytes, as a double (for the round-trip test).
double field_value(const core::Field& fd, const uint8_t* msg, uint32_t index);

}  // namespace nnfc::test
