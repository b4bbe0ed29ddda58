// Hardware in the loop (sitl/hitl.h): the Cortex-M7 flight image under QEMU flies a shortened square
// (NN_TEST_TIME 0.4 s) in lockstep over its emulated UART, with link faults at its last corner. Built by
// the host build, run by the m7 preset's CTest (m7.hitl_flight: NNFC_HITL_IMAGE names the image the m7
// build made).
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

constexpr double kTestTime = 0.4;  // NN_TEST_TIME, s per segment

// One flight as `nnfc fly` sets it up (neural controller, the robot's parameter file, the square
// mission), shortened; `hitl` attached when given options.
struct Flight {
  std::unique_ptr<Sitl> sitl;
  std::unique_ptr<Hitl> hitl;
  std::vector<std::vector<float>> applied;  // the simulator's motor commands, every step
  std::vector<double> times;                // the simulated time of every step
  double first_failsafe = -1;               // s, simulated; -1 none
  SquareFlight flight;
  HitlReport report;
};

Flight fly(const HitlOptions* hitl) {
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
  apply_param_override("NN_TEST_TIME=" + std::to_string(kTestTime), sitl.params(), "test");
  sitl.add_step_observer([&f, &sitl](const Sitl& s) {
    f.applied.push_back(s.applied_commands());
    f.times.push_back(s.time());
    if (f.first_failsafe < 0 && sitl.topics().vehicle_status.latest().failsafe) f.first_failsafe = s.time();
  });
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

// One QEMU run (each costs a minute or two of wall time here) for both checks: the square step by step
// with SITL until its last corner, then link faults there (neural mode); the failsafe lands it. The
// faults end 0.45 s before the mission does, so the pose is fresh again when position mode is asked for.
TEST_F(HitlTest, FliesTheSquareWithSitlsMotorCommandsStepByStepThenLinkFaultsFailSafe) {
  const Flight sitl = fly(nullptr);
  double square_start = -1;
  for (const auto& smp : sitl.flight.samples)
    if (smp.mission_segment >= 0) {
      square_start = smp.t;
      break;
    }
  ASSERT_GT(square_start, 0);
  HitlOptions o;
  o.image = image();
  o.log_file = (std::filesystem::temp_directory_path() / "nnfc_hitl_test.ulg").string();
  // 0.3 s without a pose (the position goes stale after 100 ms) and every 10th IMU frame corrupted.
  o.fault_begin_s = square_start + 4 * kTestTime + 0.05;
  o.fault_end_s = o.fault_begin_s + 0.3;
  o.drop_odometry = true;
  o.corrupt_every = 10;
  const Flight hitl = fly(&o);
  const auto& s = hitl.flight.summary;
  EXPECT_TRUE(s.completed) << s.failure;
  EXPECT_TRUE(s.scored);
  // The faults, and nothing before them, made the failsafe.
  EXPECT_GE(s.failsafes, 1);
  EXPECT_GE(hitl.first_failsafe, o.fault_begin_s);
  EXPECT_LT(hitl.first_failsafe, o.fault_end_s + 0.1);
  EXPECT_EQ(sitl.first_failsafe, -1);
  const HitlReport& r = hitl.report;
  EXPECT_GT(r.frames_dropped, 20u);
  EXPECT_GT(r.frames_corrupted, 10u);
  EXPECT_GE(r.image_crc_errors, r.frames_corrupted);  // the image rejected every corrupted frame
  // Against the SITL board beside it on the same inputs, faults included: every step of the flight.
  EXPECT_EQ(r.mode_mismatches, 0u);
  EXPECT_EQ(r.publish_mismatches, 0u);
  EXPECT_GT(r.compared, 1000u);
  EXPECT_LT(r.max_thrust_diff, 1e-5);
  // Against a SITL flight of its own with the same seed, every step of the simulator until the faults.
  const int fac = sitl.sitl->params().find("THR_MDL_FAC");
  const float k = sitl.sitl->params().get(fac);
  double worst = 0;
  size_t worst_step = 0, steps = 0;
  for (size_t i = 0; i < sitl.applied.size() && i < hitl.applied.size() && sitl.times[i] < o.fault_begin_s; ++i) {
    ASSERT_EQ(hitl.times[i], sitl.times[i]) << "at step " << i;
    ASSERT_EQ(hitl.applied[i].size(), sitl.applied[i].size()) << "at step " << i;
    for (size_t j = 0; j < sitl.applied[i].size(); ++j) {
      const double d = std::fabs(core::command_to_thrust_fraction(hitl.applied[i][j], k) -
                                 core::command_to_thrust_fraction(sitl.applied[i][j], k));
      if (d > worst) worst = d, worst_step = i;
    }
    steps = i + 1;
  }
  EXPECT_GT(sitl.times.at(steps), o.fault_begin_s - 0.01);  // compared up to the faults
  EXPECT_LT(worst, 1e-5) << "at step " << worst_step;
  RecordProperty("max_thrust_diff_vs_sitl", std::to_string(worst));
  std::printf("HITL: %llu control steps, max thrust difference %.3g vs SITL (%zu steps until the faults), %.3g vs "
              "the board beside it; %.0f instructions per step (min %llu, max %llu); %.1f s wall\n",
              static_cast<unsigned long long>(r.control_steps), worst, steps, r.max_thrust_diff, r.step.mean,
              static_cast<unsigned long long>(r.step.min), static_cast<unsigned long long>(r.step.max), r.wall_s);
  std::printf("HITL faults: %llu frames dropped, %llu corrupted, %u rejected by the image (CRC); %d failsafe(s) "
              "from %.3f s (faults from %.3f s); %s\n",
              static_cast<unsigned long long>(r.frames_dropped), static_cast<unsigned long long>(r.frames_corrupted),
              r.image_crc_errors, s.failsafes, hitl.first_failsafe, o.fault_begin_s,
              s.completed ? "landed" : s.failure.c_str());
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
