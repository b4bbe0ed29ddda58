// Hardware in the loop (sitl/hitl.h): the Cortex-M7 flight image under QEMU flies a shortened square
// (NN_TEST_TIME 0.4 s) in lockstep over its emulated UART. Built by the host build, run by the m7
// preset's CTest (m7.hitl_flight: NNFC_HITL_IMAGE names the image the m7 build made).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/thrust_curve.h"
#include "sim/config_file.h"
#include "sim/robot_config.h"
#include "sitl/controllers.h"
#include "sitl/hitl.h"
#include "sitl/param_file.h"
#include "sitl/square_flight.h"
#include "ulog/ulog_reader.h"

namespace nnfc::sitl {
namespace {

std::string source(const std::string& rel) { return std::string(NNFC_SOURCE_DIR) + "/" + rel; }

std::string image() {
  const char* e = std::getenv("NNFC_HITL_IMAGE");
  return e ? e : source("build/m7/firmware/boards/cortex_m7/nnfc_m7_hitl.elf");
}

// One flight as `nnfc fly` sets it up (neural controller, the robot's parameter file, the square
// mission), shortened; `hitl` attached when given options.
struct Flight {
  std::unique_ptr<Sitl> sitl;
  std::unique_ptr<Hitl> hitl;
  std::vector<std::vector<float>> applied;  // the simulator's motor commands, every step
  SquareFlight flight;
  HitlReport report;
};

Flight fly(const HitlOptions* hitl, double test_time = 0.4) {
  Flight f;
  const std::string robot_file = source("configs/robots/x500.yaml");
  const sim::RobotConfig robot = sim::load_robot_config(robot_file);
  SitlOptions so;
  so.seed = 1;
  f.sitl = std::make_unique<Sitl>(robot, so);
  Sitl& sitl = *f.sitl;
  const PreparedController prepared = find_controller("neural")->prepare(sitl, ControllerOptions{});
  load_param_file(default_param_file(robot_file, robot.name), sitl.params(), &robot);
  load_param_file(source("configs/missions/square.yaml"), sitl.params(), &robot);
  apply_param_override("NN_TEST_TIME=" + std::to_string(test_time), sitl.params(), "test");
  sitl.add_step_observer([&f](const Sitl& s) { f.applied.push_back(s.applied_commands()); });
  if (hitl) {
    f.hitl = std::make_unique<Hitl>(sitl, *hitl);
    f.hitl->start();
  }
  SquareFlightOptions fo;
  fo.flight_mode = prepared.flight_mode;
  fo.hover_before = 0.5;
  f.flight = fly_square(sitl, fo);
  if (hitl) f.report = f.hitl->finish();
  return f;
}

class HitlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(image())) GTEST_SKIP() << image() << " not built (m7 preset)";
  }
};

TEST_F(HitlTest, FliesTheSquareWithSitlsMotorCommandsStepByStep) {
  const Flight sitl = fly(nullptr);
  HitlOptions o;
  o.image = image();
  o.log_file = (std::filesystem::temp_directory_path() / "nnfc_hitl_test.ulg").string();
  const Flight hitl = fly(&o);
  const auto& s = hitl.flight.summary;
  EXPECT_TRUE(s.completed) << s.failure;
  EXPECT_TRUE(s.scored);
  EXPECT_EQ(s.failsafes, 0);
  const HitlReport& r = hitl.report;
  EXPECT_EQ(r.mode_mismatches, 0u);
  EXPECT_EQ(r.publish_mismatches, 0u);
  EXPECT_GT(r.compared, 1000u);
  EXPECT_LT(r.max_thrust_diff, 1e-5);
  // Against a SITL flight of its own with the same seed, every step of the simulator.
  ASSERT_EQ(hitl.applied.size(), sitl.applied.size());
  const int fac = sitl.sitl->params().find("THR_MDL_FAC");
  const float k = sitl.sitl->params().get(fac);
  double worst = 0;
  size_t worst_step = 0;
  for (size_t i = 0; i < sitl.applied.size(); ++i)
    for (size_t j = 0; j < sitl.applied[i].size(); ++j) {
      const double d = std::fabs(core::command_to_thrust_fraction(hitl.applied[i][j], k) -
                                 core::command_to_thrust_fraction(sitl.applied[i][j], k));
      if (d > worst) worst = d, worst_step = i;
    }
  EXPECT_LT(worst, 1e-5) << "at step " << worst_step;
  RecordProperty("max_thrust_diff_vs_sitl", std::to_string(worst));
  std::printf("HITL: %llu control steps, max thrust difference %.3g vs SITL, %.3g vs the board beside it; "
              "%.0f instructions per step (min %llu, max %llu); %.1f s wall\n",
              static_cast<unsigned long long>(r.control_steps), worst, r.max_thrust_diff, r.step.mean,
              static_cast<unsigned long long>(r.step.min), static_cast<unsigned long long>(r.step.max), r.wall_s);
  // Counts: every control step counted, the neural module in them.
  EXPECT_EQ(r.step.n, r.control_steps);
  ASSERT_FALSE(r.modules.empty());
  bool neural = false;
  for (const auto& m : r.modules) neural |= m.name == "neural" && m.max > 1000;
  EXPECT_TRUE(neural);
  // The image's own ULog, written at the end.
  const ulog::Log log = ulog::Log::read_file(o.log_file);
  const size_t motors = log.topic("actuator_motors").size();
  EXPECT_GT(motors, 100u);
  // ... and @foxglove/ulog, an independent reader, opens it and counts the same.
  const std::string dump = o.log_file + ".json";
  const std::string cmd = "node " + source("tests/oracles/ulog_dump.js") + " " + o.log_file + " > " + dump;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(dump);
  const nlohmann::json j = nlohmann::json::parse(in);
  size_t foxglove_motors = 0;
  for (const auto& sub : j["subscriptions"])
    if (sub["name"] == "actuator_motors") foxglove_motors = sub["count"].get<size_t>();
  EXPECT_EQ(foxglove_motors, motors);
  EXPECT_EQ(j["dropouts"].size(), 0u);
}

TEST_F(HitlTest, LinkFaultsLeadToTheStaleInputFailsafeNotAHang) {
  HitlOptions o;
  o.image = image();
  // 0.3 s without a pose (the position goes stale after 100 ms) and every 10th IMU frame corrupted,
  // from the middle of the square on.
  o.fault_begin_s = 0;
  o.fault_end_s = 0;
  o.drop_odometry = true;
  o.corrupt_every = 10;
  // The window in simulated time: the square starts after arming, takeoff (~2-3 s) and the hover.
  Flight probe = fly(nullptr);
  double square_start = -1;
  for (const auto& smp : probe.flight.samples)
    if (smp.mission_segment >= 0) {
      square_start = smp.t;
      break;
    }
  ASSERT_GT(square_start, 0);
  o.fault_begin_s = square_start + 0.8;
  o.fault_end_s = o.fault_begin_s + 0.3;
  const Flight hitl = fly(&o);
  const HitlReport& r = hitl.report;
  EXPECT_GT(r.frames_dropped, 20u);
  EXPECT_GT(r.frames_corrupted, 10u);
  EXPECT_GE(r.image_crc_errors, r.frames_corrupted);  // the image rejected every corrupted frame
  EXPECT_GE(hitl.flight.summary.failsafes, 1);
  EXPECT_EQ(r.mode_mismatches, 0u);
  std::printf("HITL faults: %llu frames dropped, %llu corrupted, %u rejected by the image (CRC); %d failsafe(s); %s\n",
              static_cast<unsigned long long>(r.frames_dropped), static_cast<unsigned long long>(r.frames_corrupted),
              r.image_crc_errors, hitl.flight.summary.failsafes,
              hitl.flight.summary.completed ? "landed" : hitl.flight.summary.failure.c_str());
}

TEST_F(HitlTest, AnImageThatStopsAnsweringIsAClearErrorNotAHang) {
  // An image that is no HITL image: it exits at once, so QEMU closes the link.
  HitlOptions o;
  o.image = std::filesystem::path(image()).parent_path().parent_path().parent_path().parent_path() / "tests/m7/m7_selftest.elf";
  o.reply_timeout_s = 5;
  const sim::RobotConfig robot = sim::load_robot_config(source("configs/robots/x500.yaml"));
  Sitl sitl(robot);
  Hitl h(sitl, o);
  try {
    h.start();
    for (int k = 0; k < 2000; ++k) sitl.step();
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("hardware in the loop"), std::string::npos) << what;
    EXPECT_NE(what.find("m7_selftest.elf"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace nnfc::sitl
