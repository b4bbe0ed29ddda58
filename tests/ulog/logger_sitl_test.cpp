// The logger module on a whole SITL square flight: every publication of a logged topic reaches the log
// (the square flight sends two commands between two control steps three times), and the motors are
// logged off (NaN, PX4's "disarmed") once the vehicle has landed and disarmed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "modules/logger/logger.h"
#include "sitl/param_file.h"
#include "sitl/square_flight.h"
#include "ulog/ulog_reader.h"

namespace nnfc {
namespace {

struct Sink final : logger::ByteSink {
  std::vector<uint8_t> bytes;
  bool write(const uint8_t* d, size_t n) override {
    bytes.insert(bytes.end(), d, d + n);
    return true;
  }
};

TEST(LoggerSitl, SquareFlightLosesNoPublicationAndEndsWithMotorsOff) {
  const auto robot = sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/x500.yaml");
  sitl::Sitl s(robot);
  sitl::load_param_file(std::string(NNFC_SOURCE_DIR) + "/configs/missions/square.yaml", s.params(), &robot);
  Sink sink;
  logger::Logger lg(s.context(), sink, "sitl");
  ASSERT_TRUE(lg.init()) << lg.error();
  const uint32_t acks_before = s.topics().vehicle_command_ack.generation();
  const uint32_t status_before = s.topics().vehicle_status.generation();
  sitl::SquareFlightOptions o;
  o.flight_mode = "position";
  const sitl::SquareFlight f = sitl::fly_square(s, o);
  ASSERT_TRUE(f.summary.completed) << f.summary.failure;
  EXPECT_EQ(lg.lost(), 0u);
  EXPECT_EQ(lg.dropped(), 0u);

  const ulog::Log log = ulog::Log::parse(sink.bytes, "sitl.ulg");
  const ulog::Topic* acks = log.find("vehicle_command_ack");
  const ulog::Topic* status = log.find("vehicle_status");
  ASSERT_NE(acks, nullptr);
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(acks->series("command").size(), s.topics().vehicle_command_ack.generation() - acks_before);
  EXPECT_EQ(status->series("arming_state").size(), s.topics().vehicle_status.generation() - status_before);
  const ulog::Topic* motors = log.find("actuator_motors");
  ASSERT_NE(motors, nullptr);
  const std::vector<double> m1 = motors->series("control[0]");
  ASSERT_FALSE(m1.empty());
  EXPECT_TRUE(std::isnan(m1.back())) << "last logged motor command " << m1.back() << " after disarm";
}

}  // namespace
}  // namespace nnfc
