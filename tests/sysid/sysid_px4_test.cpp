// PX4's own logs (../shared/testdata/ulog): sample.ulg (AUAV X21, PX4 of 2017) is a bench log, never armed:
// identification must say so, naming the file; the PWM outputs normalize by its PWM_MIN/PWM_MAX.
// sample_log_small.ulg (CubeOrange, v1.11.2 sysid branch, a VTOL with its lift motors on MAIN 5-8) hops
// for about a second: too little for most values, which must be reported as not identified.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/robot_config.h"
#include "sysid/flight_data.h"
#include "sysid/identify.h"
#include "ulog/px4_signals.h"
#include "ulog/ulog_reader.h"

namespace nnfc {
namespace {

std::string testdata(const char* f) { return std::string(NNFC_TESTDATA) + "/ulog/" + f; }
const sim::RobotConfig& x500() {
  static const sim::RobotConfig r = sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/x500.yaml");
  return r;
}

TEST(SysidPx4, PwmRangeFromTheLogsParameters) {
  const ulog::Log a = ulog::Log::read_file(testdata("sample.ulg"));
  const ulog::PwmRange r = ulog::pwm_range(a, 0);
  EXPECT_EQ(r.min, 1075);  // PWM_MIN
  EXPECT_EQ(r.max, 1950);  // PWM_MAX
  const ulog::Log b = ulog::Log::read_file(testdata("sample_log_small.ulg"));
  const ulog::PwmRange r3 = ulog::pwm_range(b, 2);  // PWM_MAIN_MIN3 = 950 set, PWM_MAIN_MAX3 = -1 (unset)
  EXPECT_EQ(r3.min, 950);
  EXPECT_EQ(r3.max, 2000);  // PWM_MAX
  const auto m = ulog::motor_commands(a, 4);
  ASSERT_TRUE(m.has_value());
  for (size_t i = 0; i < m->t_s.size(); ++i) EXPECT_FALSE(m->armed[0][i]);  // 900 us: PWM_DISARMED
}

TEST(SysidPx4, BenchLogSaysNothingToIdentify) {
  const std::string path = testdata("sample.ulg");
  const ulog::Log log = ulog::Log::read_file(path);
  const sysid::FlightData d = sysid::load_flight(log, path, {});
  EXPECT_EQ(d.airborne_s, 0.0);
  sysid::SysidOptions so;
  so.mass = 1.5;
  try {
    sysid::identify(d, x500(), so);
    FAIL() << "identified from a log that never flew";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sample.ulg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nothing to identify"), std::string::npos) << e.what();
  }
}

TEST(SysidPx4, CubeOrangeHopIsTooShortButReadable) {
  const std::string path = testdata("sample_log_small.ulg");
  const ulog::Log log = ulog::Log::read_file(path);
  sysid::FlightDataOptions fo;
  fo.channels = {4, 5, 6, 7};
  fo.trim_s = 0.1;
  fo.min_segment_s = 0.5;
  const sysid::FlightData d = sysid::load_flight(log, path, fo);
  EXPECT_GT(d.gyro_rate_hz, 150.0);
  EXPECT_NEAR(d.command_rate_hz, 10.0, 1.0);  // actuator_outputs logged at 10 Hz
  EXPECT_GT(d.airborne_s, 0.3);
  EXPECT_LT(d.airborne_s, 2.0);
}

}  // namespace
}  // namespace nnfc
