// System identification (issue 15) on a SITL flight of a vehicle that differs from the robot config it
// is given as base: slower motors, less thrust, more inertia, more mass (weighed). A short square
// (2 s per setpoint) keeps the test to a few seconds of CPU. Plus bad input: not a ULog, missing
// topics, a zero mass, a log that never flies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sitl/param_file.h"
#include "sitl/square_flight.h"
#include "modules/logger/logger.h"
#include "sim/robot_config.h"
#include "sysid/flight_data.h"
#include "sysid/identify.h"
#include "sysid/replay.h"
#include "sysid/robot_yaml.h"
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

const sim::RobotConfig& x500() {
  static const sim::RobotConfig r = sim::load_robot_config(std::string(NNFC_SOURCE_DIR) + "/configs/robots/x500.yaml");
  return r;
}

// The flown vehicle: motors 2x slower, thrust x0.85, inertia x1.3, mass x1.2 (the case).
sim::ParamScales perturbed() {
  sim::ParamScales s;
  s.motor_time_constant = 2.0;
  s.thrust_coefficient = 0.85;
  s.inertia = Eigen::Vector3d::Constant(1.3);
  s.mass = 1.2;
  return s;
}

// The classical cascade on a short square, logged as `nnfc fly --ulog` logs it.
const std::vector<uint8_t>& sitl_log() {
  static const std::vector<uint8_t> bytes = [] {
    sitl::SitlOptions so;
    so.vehicle_scales = perturbed();
    sitl::Sitl s(x500(), so);
    sitl::load_param_file(std::string(NNFC_SOURCE_DIR) + "/configs/missions/square.yaml", s.params(), &x500());
    s.params().set("NN_TEST_TIME", 2.0f);
    Sink sink;
    logger::Logger lg(s.context(), sink, "sitl");
    if (!lg.init(logger::kSitlTopics)) throw std::runtime_error(lg.error());
    sitl::SquareFlightOptions o;
    o.flight_mode = "offboard";
    o.hover_before = 1.0;
    const sitl::SquareFlight f = sitl::fly_square(s, o);
    if (!f.summary.completed) throw std::runtime_error("sitl flight: " + f.summary.failure);
    lg.stop_triggers();
    return sink.bytes;
  }();
  return bytes;
}

sysid::SysidResult identify_sitl(const ulog::Log& log) {
  sysid::FlightDataOptions fo;
  const sysid::FlightData d = sysid::load_flight(log, "sitl.ulg", fo);
  sysid::SysidOptions so;
  so.mass = x500().mass * 1.2;
  so.bootstrap = 50;
  return sysid::identify(d, x500(), so);
}

const sysid::Estimate& find(const sysid::SysidResult& r, const std::string& key) {
  for (const auto& e : r.estimates)
    if (e.key == key) return e;
  throw std::runtime_error("no estimate " + key);
}

TEST(SysidSitl, LogCarriesRawImuAndMotorsAtTheGyroRate) {
  const ulog::Log log = ulog::Log::parse(sitl_log(), "sitl.ulg");
  for (const char* name : {"sensor_gyro", "sensor_accel", "actuator_motors"}) {
    const ulog::Topic* t = log.find(name);
    ASSERT_NE(t, nullptr) << name;
    const auto ts = t->times_s();
    ASSERT_GT(ts.size(), 100u) << name;
    const double rate = static_cast<double>(ts.size() - 1) / (ts.back() - ts.front());
    EXPECT_NEAR(rate, 650.0, 15.0) << name;
  }
}

TEST(SysidSitl, IdentifiesThePerturbedVehicle) {
  const ulog::Log log = ulog::Log::parse(sitl_log(), "sitl.ulg");
  const sysid::SysidResult r = identify_sitl(log);
  const auto& mc = x500().motors.front();
  const auto& tmax = find(r, "motor_model.max_thrust");
  const auto& up = find(r, "motor_model.time_constant_up");
  const auto& down = find(r, "motor_model.time_constant_down");
  const auto& ixx = find(r, "inertia[0][0]");
  const auto& iyy = find(r, "inertia[1][1]");
  ASSERT_TRUE(tmax.identified) << tmax.note;
  ASSERT_TRUE(up.identified) << up.note;
  ASSERT_TRUE(ixx.identified) << ixx.note;
  ASSERT_TRUE(iyy.identified) << iyy.note;
  EXPECT_NEAR(tmax.value / (mc.max_thrust * 0.85), 1.0, 0.10);
  EXPECT_NEAR(up.value / (mc.time_constant_up * 2.0), 1.0, 0.20);
  ASSERT_TRUE(down.identified) << down.note;
  EXPECT_NEAR(down.value / (mc.time_constant_down * 2.0), 1.0, 0.20);
  EXPECT_NEAR(ixx.value / (x500().inertia(0, 0) * 1.3), 1.0, 0.20);
  EXPECT_NEAR(iyy.value / (x500().inertia(1, 1) * 1.3), 1.0, 0.20);
  // Uncertainties are reported and not absurd.
  EXPECT_GT(tmax.std, 0.0);
  EXPECT_LT(tmax.std, 0.1 * tmax.value);
  // The identified config replays the log better than the base does.
  const sysid::FlightData d = sysid::load_flight(log, "sitl.ulg", {});
  const sysid::Replay rid = sysid::replay(d, r.robot, 0.5, r.cutoff_hz);
  sim::RobotConfig base = x500();
  base.mass *= 1.2;
  const sysid::Replay rb = sysid::replay(d, base, 0.5, r.cutoff_hz);
  EXPECT_LT(rid.rate_rms.head<2>().norm(), rb.rate_rms.head<2>().norm());
  EXPECT_LT(rid.fz_rms, rb.fz_rms);
}

TEST(SysidSitl, WritesAConfigThatLoadsBack) {
  const ulog::Log log = ulog::Log::parse(sitl_log(), "sitl.ulg");
  const sysid::SysidResult r = identify_sitl(log);
  const std::string yaml = sysid::robot_yaml(r.robot, {"test"});
  const sim::RobotConfig back = sim::parse_robot_config(yaml, "sysid.yaml");
  EXPECT_NEAR(back.mass, x500().mass * 1.2, 1e-4);
  EXPECT_NEAR(back.motors[0].max_thrust, r.robot.motors[0].max_thrust, 1e-4);
  ASSERT_EQ(back.motors.size(), x500().motors.size());
  for (size_t j = 0; j < back.motors.size(); ++j) {
    EXPECT_EQ(back.motors[j].position, x500().motors[j].position);  // geometry kept
    EXPECT_EQ(back.motors[j].direction, x500().motors[j].direction);
  }
}

TEST(SysidBadInput, ZeroMassIsRefused) {
  const ulog::Log log = ulog::Log::parse(sitl_log(), "sitl.ulg");
  const sysid::FlightData d = sysid::load_flight(log, "sitl.ulg", {});
  sysid::SysidOptions so;
  so.mass = 0;
  try {
    sysid::identify(d, x500(), so);
    FAIL() << "mass 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--mass"), std::string::npos) << e.what();
  }
}

TEST(SysidBadInput, NotAULogNamesTheFile) {
  const std::string path = std::string(NNFC_SOURCE_DIR) + "/README.md";
  try {
    ulog::Log::read_file(path);
    FAIL() << "README.md read as a ULog";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("README.md"), std::string::npos) << e.what();
  }
}

// A motor slot the log does not have: a clear error naming the file and the slot, no crash.
TEST(SysidBadInput, MissingTopicsAreNamed) {
  const ulog::Log log = ulog::Log::parse(sitl_log(), "sitl.ulg");
  sysid::FlightDataOptions fo;
  fo.channels = {0, 1, 2, 9};
  try {
    sysid::load_flight(log, "sitl.ulg", fo);
    FAIL() << "slot 10 accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sitl.ulg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("slot 10"), std::string::npos) << e.what();
  }
}

TEST(SysidBadInput, GroundOnlyLogSaysNothingToIdentify) {
  // The first second of the SITL log: the vehicle sits disarmed on the ground.
  sitl::Sitl s(x500());
  Sink sink;
  logger::Logger lg(s.context(), sink, "sitl");
  ASSERT_TRUE(lg.init(logger::kSitlTopics));
  s.run_for(3.0);
  lg.stop_triggers();
  const ulog::Log log = ulog::Log::parse(sink.bytes, "ground.ulg");
  try {
    const sysid::FlightData d = sysid::load_flight(log, "ground.ulg", {});
    sysid::SysidOptions so;
    so.mass = 2;
    sysid::identify(d, x500(), so);
    FAIL() << "identified from a log that never flew";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ground.ulg"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nnfc
