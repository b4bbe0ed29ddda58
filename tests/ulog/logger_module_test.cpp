// The logger module on the real middleware: topics published as a board would, the log read back.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "boards/sitl/sitl_board.h"
#include "modules/logger/logger.h"
#include "ulog/ulog_reader.h"

using namespace nnfc;

namespace {

struct VectorSink final : logger::ByteSink {
  std::vector<uint8_t> bytes;
  size_t limit = SIZE_MAX;
  bool write(const uint8_t* d, size_t n) override {
    if (bytes.size() + n > limit) return false;
    bytes.insert(bytes.end(), d, d + n);
    return true;
  }
};

constexpr core::ParamDef kParams[] = {
    {"MPC_XY_P", core::ParamType::Float, 0.95f, 0.f, 2.f, "1/s", "position gain"},
    {"NN_ENABLE", core::ParamType::Int32, 0.f, 0.f, 1.f, "", "neural mode allowed"},
};

struct Board : boards::BareBoard {
  Board() {
    EXPECT_EQ(params.add(kParams), core::ParamResult::Ok);
    clock.set_us(5'000'000);
  }
};

msg::vehicle_status_s status(uint64_t t, uint8_t nav, const char* name, uint8_t arming, bool failsafe,
                             const char* reason) {
  msg::vehicle_status_s s{};
  s.timestamp = t;
  s.nav_state = nav;
  s.arming_state = arming;
  s.failsafe = failsafe;
  std::strncpy(s.nav_state_name, name, sizeof s.nav_state_name - 1);
  std::strncpy(s.failsafe_reason, reason, sizeof s.failsafe_reason - 1);
  return s;
}

}  // namespace

TEST(LoggerModule, LogsTheTopicsParametersAndCommanderStrings) {
  Board b;
  VectorSink sink;
  logger::Logger log(b.ctx, sink, "sitl");
  ASSERT_TRUE(log.init()) << log.error();
  const uint8_t armed = msg::vehicle_status_s::kArmingStateArmed,
                disarmed = msg::vehicle_status_s::kArmingStateDisarmed;
  int n_rate = 0, n_att = 0, n_pos = 0, n_sp = 0, n_nc = 0, n_status = 0;
  for (int k = 0; k < 800; ++k) {
    b.clock.advance_us(2500);
    const uint64_t t = b.clock.now_us();
    msg::vehicle_angular_velocity_s av{};
    av.timestamp = t;
    av.xyz[2] = 0.001f * static_cast<float>(k);
    b.topics.vehicle_angular_velocity.publish(av);
    ++n_rate;
    if (k % 2 == 0) {
      msg::vehicle_attitude_s a{};
      a.timestamp = t;
      a.q[0] = 1;
      b.topics.vehicle_attitude.publish(a);
      ++n_att;
      if (k == 100) b.topics.vehicle_attitude.publish(a);  // twice in one step: one is lost
    }
    if (k % 4 == 0) {
      msg::vehicle_local_position_s p{};
      p.timestamp = t;
      p.x = static_cast<float>(k);
      b.topics.vehicle_local_position.publish(p);
      ++n_pos;
    }
    if (k % 40 == 0) {
      msg::trajectory_setpoint_s sp{};
      sp.timestamp = t;
      sp.position[2] = -1;
      b.topics.trajectory_setpoint.publish(sp);
      ++n_sp;
    }
    if (k == 0 || k == 50 || k == 300 || k == 600 || k == 790) {
      const auto s = k == 0     ? status(t, 0, "position", disarmed, false, "")
                     : k == 50  ? status(t, 0, "position", armed, false, "")
                     : k == 300 ? status(t, 4, "neural", armed, false, "")
                     : k == 600 ? status(t, 0, "position", armed, true, "position error 2.6 m")
                                : status(t, 0, "position", disarmed, false, "");
      b.topics.vehicle_status.publish(s);
      ++n_status;
    }
    if (k == 200) {
      msg::vehicle_command_ack_s ack{};
      ack.timestamp = t;
      ack.command = 176;
      ack.result = msg::vehicle_command_ack_s::kDenied;
      std::strncpy(ack.reason, "no verified model", sizeof ack.reason - 1);
      b.topics.vehicle_command_ack.publish(ack);
    }
    if (k >= 300 && k < 600) {
      msg::neural_control_s nc{};
      nc.timestamp = t;
      nc.inference_time = 93;
      b.topics.neural_control.publish(nc);
      ++n_nc;
    }
    if (k == 400) {
      ASSERT_EQ(b.params.set("NN_ENABLE", 1.f), core::ParamResult::Ok);
    }
    msg::actuator_motors_s m{};
    m.timestamp = t;
    m.control[0] = 0.5f;
    b.topics.actuator_motors.publish(m);
    b.queue.run_pending();
  }
  EXPECT_EQ(log.lost(), 1u);
  EXPECT_EQ(log.dropped(), 0u);

  const ulog::Log u = ulog::Log::parse(sink.bytes, "logger.ulg");
  EXPECT_EQ(u.start_timestamp_us(), 5'000'000u);
  EXPECT_EQ(u.info().at("sys_name").as_string(), "nnfc");
  EXPECT_EQ(u.info().at("ver_hw").as_string(), "sitl");
  EXPECT_FLOAT_EQ(u.parameters().at("MPC_XY_P").f, 0.95f);
  EXPECT_EQ(u.parameters().at("NN_ENABLE").i, 0);
  EXPECT_FALSE(u.parameters().at("NN_ENABLE").is_float);
  ASSERT_EQ(u.parameter_changes().size(), 1u);
  EXPECT_EQ(u.parameter_changes()[0].name, "NN_ENABLE");
  EXPECT_EQ(u.parameter_changes()[0].value.i, 1);
  EXPECT_EQ(u.topic("vehicle_angular_velocity").size(), static_cast<size_t>(n_rate));
  EXPECT_EQ(u.topic("vehicle_attitude").size(), static_cast<size_t>(n_att));  // the doubled one counted once
  EXPECT_EQ(u.topic("vehicle_local_position").size(), static_cast<size_t>(n_pos));
  EXPECT_EQ(u.topic("trajectory_setpoint").size(), static_cast<size_t>(n_sp));
  EXPECT_EQ(u.topic("actuator_motors").size(), 800u);
  EXPECT_EQ(u.topic("vehicle_status").size(), static_cast<size_t>(n_status));
  EXPECT_EQ(u.topic("neural_control").size(), static_cast<size_t>(n_nc));
  EXPECT_EQ(u.topic("vehicle_command_ack").size(), 1u);
  EXPECT_FLOAT_EQ(u.topic("vehicle_local_position").series("x").back(), 796.f);
  EXPECT_EQ(u.topic("neural_control").series("inference_time").front(), 93);
  EXPECT_EQ(u.sync_count(), 2u);  // at 0 s and 1 s of the 2 s flight

  std::vector<std::string> texts;
  for (const auto& s : u.logged_strings()) texts.push_back(s.text);
  const std::vector<std::string> want = {
      "[commander] mode: position",
      "[commander] armed",
      "[commander] command 176 refused: no verified model",
      "[commander] mode: neural",
      "[commander] mode: position (failsafe: position error 2.6 m)",
      "[commander] disarmed",
  };
  EXPECT_EQ(texts, want);
  EXPECT_EQ(u.logged_strings()[4].level, 4);  // warning
  EXPECT_EQ(u.logged_strings()[3].level, 6);  // info
  EXPECT_EQ(u.logged_strings()[3].timestamp_us, 5'000'000u + 301 * 2500u);
}

TEST(LoggerModule, RateLimitsAndRefusals) {
  Board b;
  VectorSink sink;
  logger::Logger log(b.ctx, sink, "sitl");
  constexpr logger::LoggedTopic kSlow[] = {{"vehicle_angular_velocity", 10000}, {"actuator_motors", 0}};
  ASSERT_TRUE(log.init(kSlow));
  for (int k = 0; k < 400; ++k) {
    b.clock.advance_us(2500);
    msg::vehicle_angular_velocity_s av{};
    av.timestamp = b.clock.now_us();
    b.topics.vehicle_angular_velocity.publish(av);
    b.queue.run_pending();
  }
  log.log_string(logger::LogLevel::Notice, "policy loaded");
  const ulog::Log u = ulog::Log::parse(sink.bytes, "slow.ulg");
  EXPECT_EQ(u.topic("vehicle_angular_velocity").size(), 100u);  // 400 Hz published, 100 Hz logged
  EXPECT_EQ(u.topic("actuator_motors").size(), 0u);
  ASSERT_EQ(u.logged_strings().size(), 1u);
  EXPECT_EQ(u.logged_strings()[0].text, "policy loaded");

  Board b2;
  logger::Logger bad(b2.ctx, sink, "sitl");
  constexpr logger::LoggedTopic kUnknown[] = {{"no_such_topic", 0}};
  EXPECT_FALSE(bad.init(kUnknown));
  EXPECT_NE(std::string(bad.error()).find("unknown topic"), std::string::npos);
  VectorSink tiny;
  tiny.limit = 100;  // not even room for the definitions
  logger::Logger full(b2.ctx, tiny, "sitl");
  EXPECT_FALSE(full.init());
  EXPECT_NE(std::string(full.error()).find("refused"), std::string::npos);
}
