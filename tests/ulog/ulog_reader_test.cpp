// The host ULog reader on real PX4 logs (../shared/testdata/ulog, from PX4/pyulog's test folder).
// Expected values come from an independent reader, @foxglove/ulog 2.3.2:
//   node tests/oracles/ulog_dump.js FILE vehicle_attitude actuator_outputs position_setpoint_triplet ...
// and are copied here as constants.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "ulog/ulog_reader.h"

using nnfc::ulog::Log;

namespace {
const std::string kSmall = std::string(NNFC_TESTDATA) + "/ulog/sample_log_small.ulg";
const std::string kSample = std::string(NNFC_TESTDATA) + "/ulog/sample.ulg";

size_t total_data(const Log& log) {
  size_t n = 0;
  for (const auto& t : log.topics()) n += t.size();
  return n;
}

std::vector<uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string error_of(const std::vector<uint8_t>& bytes) {
  try {
    Log::parse(bytes, "bad.ulg");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(UlogReader, SampleLogSmall) {
  const Log log = Log::read_file(kSmall);
  EXPECT_EQ(log.version(), 1);
  EXPECT_EQ(log.start_timestamp_us(), 20309082u);
  EXPECT_EQ(log.formats().size(), 82u);
  EXPECT_EQ(log.parameters().size(), 980u);
  EXPECT_EQ(log.topics().size(), 72u);
  EXPECT_EQ(log.data_message_count(), 14604u);
  EXPECT_EQ(total_data(log), 14604u);
  EXPECT_EQ(log.sync_count(), 12u);
  EXPECT_FALSE(log.truncated());

  EXPECT_EQ(log.info().at("sys_name").as_string(), "PX4");
  EXPECT_EQ(log.info().at("ver_hw").as_string(), "CUBEPILOT_CUBEORANGE");
  EXPECT_EQ(log.info().at("ver_sw_release").as_int(), 17498624);
  EXPECT_EQ(log.info().at("sys_toolchain_ver").as_string(), "9.3.1 20200408 (release)");
  // Multi-info pieces per name: 89 + 11 in the definitions, 31 in the data section (foxglove only reports the
  // first two, grouped by full "char[N] name" key; the 31 are 'M' messages it yields from readMessages()).
  ASSERT_EQ(log.info_multi().size(), 3u);
  const auto& perf = log.info_multi().at("perf_counter_preflight");
  EXPECT_EQ(perf.size(), 89u);
  EXPECT_EQ(perf[0].as_string(), "vehicle_imu: gyro data gap: 1 events");
  EXPECT_EQ(log.info_multi().at("boot_console_output").size(), 11u);
  EXPECT_EQ(log.info_multi().at("perf_top_preflight").size(), 31u);
  EXPECT_NE(log.info_multi().at("perf_top_preflight")[0].as_string().find("PID COMMAND"), std::string::npos);

  EXPECT_FLOAT_EQ(log.parameters().at("ASPD_BETA_NOISE").value(), 0.3f);
  EXPECT_TRUE(log.parameters().at("ASPD_BETA_NOISE").is_float);
  EXPECT_EQ(log.parameters().at("ASPD_BETA_GATE").i, 1);
  EXPECT_FALSE(log.parameters().at("ASPD_BETA_GATE").is_float);

  ASSERT_EQ(log.logged_strings().size(), 3u);
  EXPECT_EQ(log.logged_strings()[0].level, 6);  // '6' = info
  EXPECT_EQ(log.logged_strings()[0].timestamp_us, 22683736u);
  EXPECT_EQ(log.logged_strings()[0].text, "[commander] Takeoff detected");
  EXPECT_EQ(log.logged_strings()[2].text, "[commander] Disarmed by landing");
  ASSERT_EQ(log.dropouts().size(), 1u);
  EXPECT_EQ(log.dropouts()[0].duration_ms, 30);

  const auto& att = log.topic("vehicle_attitude");
  ASSERT_EQ(att.size(), 1298u);
  EXPECT_EQ(att.timestamp_us(0), 20326716u);
  EXPECT_FLOAT_EQ(att.value(0, att.leaf("q[0]")), 0.9926282167434692f);
  EXPECT_FLOAT_EQ(att.value(0, att.leaf("q[3]")), 0.12082850188016891f);
  EXPECT_EQ(att.value(0, att.leaf("quat_reset_counter")), 2);
  EXPECT_EQ(att.timestamp_us(att.size() - 1), 26822868u);
  EXPECT_FLOAT_EQ(att.series("q[3]").back(), 0.01728854700922966f);

  const auto& out1 = log.topic("actuator_outputs", 1);
  EXPECT_EQ(out1.size(), 65u);
  EXPECT_EQ(out1.value(0, out1.leaf("noutputs")), 4);
  EXPECT_EQ(out1.value(0, out1.leaf("output[1]")), 1500);
  EXPECT_EQ(log.topic("actuator_outputs", 0).series("output[0]").front(), 1596);
  EXPECT_EQ(log.topic("sensor_gyro", 2).size(), 6u);
  EXPECT_EQ(log.topic("sensor_mag", 2).size(), 0u);  // subscribed, never logged
  EXPECT_EQ(log.find("sensor_mag", 3), nullptr);

  // Nested formats are flattened.
  const auto& triplet = log.topic("position_setpoint_triplet");
  ASSERT_EQ(triplet.size(), 1u);
  EXPECT_EQ(triplet.timestamp_us(0), 1425101u);
  EXPECT_EQ(triplet.value(0, triplet.leaf("current.timestamp")), 1425100);
  EXPECT_EQ(triplet.value(0, triplet.leaf("current.loiter_radius")), 100);
  EXPECT_EQ(triplet.value(0, triplet.leaf("current.acceptance_radius")), 3);
  EXPECT_EQ(triplet.value(0, triplet.leaf("current.cruising_speed")), -1);
  EXPECT_EQ(triplet.value(0, triplet.leaf("current.type")), 5);
  EXPECT_TRUE(std::isnan(triplet.value(0, triplet.leaf("current.lat"))));  // null (NaN) in foxglove's JSON
  EXPECT_FALSE(triplet.has("current._padding0"));

  const auto& lpos = log.topic("vehicle_local_position");
  EXPECT_EQ(lpos.size(), 636u);
  EXPECT_FLOAT_EQ(lpos.value(0, lpos.leaf("z")), -1.1676559448242188f);
  EXPECT_FLOAT_EQ(lpos.value(0, lpos.leaf("delta_xy[1]")), 1.0169349025090924e-06f);
  EXPECT_FLOAT_EQ(lpos.series("vz").back(), 0.13641217350959778f);
  EXPECT_THROW(lpos.leaf("no_such_field"), std::runtime_error);
}

TEST(UlogReader, SampleLogVersion0WithParameterChangesAndDropouts) {
  const Log log = Log::read_file(kSample);
  EXPECT_EQ(log.version(), 0);
  EXPECT_EQ(log.start_timestamp_us(), 112500176u);
  EXPECT_EQ(log.formats().size(), 103u);
  EXPECT_EQ(log.parameters().size(), 493u);
  EXPECT_EQ(log.topics().size(), 43u);
  EXPECT_EQ(log.data_message_count(), 64542u);
  EXPECT_EQ(log.parameter_changes().size(), 6u);
  EXPECT_EQ(log.info().at("ver_hw").as_string(), "AUAV_X21");
  EXPECT_EQ(log.info().at("ver_sw").as_string(), "fd483321a5cf50ead91164356d15aa474643aa73");
  EXPECT_FLOAT_EQ(log.parameters().at("ATT_W_ACC").value(), 0.2f);

  ASSERT_EQ(log.dropouts().size(), 4u);
  const std::vector<int> durations = {0, 26, 31, 62};
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(log.dropouts()[i].duration_ms, durations[i]);
  ASSERT_EQ(log.logged_strings().size(), 4u);
  EXPECT_EQ(log.logged_strings()[3].level, 3);  // '3' = error
  EXPECT_EQ(log.logged_strings()[3].timestamp_us, 176408129u);
  EXPECT_EQ(log.logged_strings()[3].text, "[sensors] no barometer found on /dev/baro0 (2)");

  const auto& att = log.topic("vehicle_attitude");
  ASSERT_EQ(att.size(), 6461u);
  EXPECT_EQ(att.timestamp_us(0), 112574307u);
  EXPECT_FLOAT_EQ(att.value(0, att.leaf("rollspeed")), -0.0004259266424924135f);
  EXPECT_FLOAT_EQ(att.value(0, att.leaf("q[2]")), 0.048174899071455f);
  EXPECT_FLOAT_EQ(att.series("q[3]").back(), -0.3043547570705414f);

  const auto& sc = log.topic("sensor_combined");
  ASSERT_EQ(sc.size(), 17070u);
  EXPECT_EQ(sc.value(0, sc.leaf("magnetometer_timestamp_relative")), -5189);
  EXPECT_EQ(sc.value(0, sc.leaf("baro_timestamp_relative")), 2147483647);
  EXPECT_FLOAT_EQ(sc.value(0, sc.leaf("accelerometer_m_s2[2]")), -9.63039493560791f);
  EXPECT_EQ(sc.timestamp_us(sc.size() - 1), 181493506u);
  EXPECT_EQ(log.topic("sensor_preflight").size(), 17072u);
  EXPECT_EQ(log.topic("distance_sensor", 2).size(), 0u);
}

TEST(UlogReader, BadInputGetsAClearError) {
  EXPECT_NE(error_of({}).find("too short"), std::string::npos);
  std::vector<uint8_t> bytes = file_bytes(kSmall);
  ASSERT_GT(bytes.size(), 100000u);
  std::vector<uint8_t> bad_magic = bytes;
  bad_magic[1] = 'X';
  EXPECT_NE(error_of(bad_magic).find("bad magic"), std::string::npos);
  try {
    Log::read_file("/nonexistent/x.ulg");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.ulg"), std::string::npos);
  }
  // An unknown incompatible flag means the file must not be read (ULog spec).
  std::vector<uint8_t> incompat = bytes;
  ASSERT_EQ(incompat[16 + 2], 'B');
  incompat[16 + 3 + 8] = 0x02;
  EXPECT_NE(error_of(incompat).find("incompatible flag"), std::string::npos);
  // A log cut off mid-message reads up to the cut.
  std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2) + 1);
  const Log half = Log::parse(cut, "cut.ulg");
  EXPECT_GT(half.data_message_count(), 1000u);
  EXPECT_LT(half.data_message_count(), 14604u);
  EXPECT_TRUE(half.truncated());
  // Every truncation point either reads or throws a runtime_error: never a crash.
  for (size_t n = 0; n < 40000; n += 97) {
    std::vector<uint8_t> part(bytes.begin(), bytes.begin() + static_cast<long>(n));
    try {
      Log::parse(part, "part.ulg");
    } catch (const std::runtime_error&) {
    }
  }
}
