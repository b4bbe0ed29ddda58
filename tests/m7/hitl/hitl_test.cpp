// Hardware in the loop (sitl/hitl.h): the Cortex-M7 flight image under QEMU flies a shortened square
// (NN_TEST_TIME 0.4 s) in lockstep over its emulated UART. Built by the host build, run by the m7
// preset's CTest (m7.hitl_flight: NNFC_HITL_IMAGE names the image the m7 build made).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "core/sha256.h"
#include "core/thrust_curve.h"
#include "export/quantize.h"
#include "export/tflite_reader.h"
#include "export/tflite_writer.h"
#include "nn/nn.h"
#include "nn/steps.h"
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

// The SITL twin of both flights below, as `nnfc fly` sets it up: the x500 (seed 1) in *sitl, the neural
// controller flying `policy` ("" the board's default) prepared on it, the robot's parameter file loaded.
// The returned PreparedController holds the controller's resources: keep it for the flight.
PreparedController make_twin(std::unique_ptr<Sitl>& sitl, const std::string& policy) {
  const std::string robot_file = source("configs/robots/x500.yaml");
  const sim::RobotConfig robot = sim::load_robot_config(robot_file);
  SitlOptions so;
  so.seed = 1;
  sitl = std::make_unique<Sitl>(robot, so);
  ControllerOptions co;
  co.policy = policy;
  PreparedController prepared = find_controller("neural")->prepare(*sitl, co);
  load_param_file(default_param_file(robot_file, robot.name), sitl->params(), &robot);
  return prepared;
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

// `policy`: the file the SITL board flies ("" its default; the HITL image gets it from HitlOptions::policy).
// `before`: runs after Hitl::start(), before the flight.
Flight fly(const HitlOptions* hitl, double test_time = 0.4, const std::string& policy = "",
           const std::function<void(Hitl&)>& before = {}) {
  Flight f;
  const PreparedController prepared = make_twin(f.sitl, policy);
  Sitl& sitl = *f.sitl;
  load_param_file(source("configs/missions/square.yaml"), sitl.params(), &sitl.robot());
  apply_param_override("NN_TEST_TIME=" + std::to_string(test_time), sitl.params(), "test");
  sitl.add_step_observer([&f](const Sitl& s) { f.applied.push_back(s.applied_commands()); });
  if (hitl) {
    f.hitl = std::make_unique<Hitl>(sitl, *hitl);
    f.hitl->start();
    if (before) before(*f.hitl);
  }
  SquareFlightOptions fo;
  fo.flight_mode = prepared.flight_mode;
  fo.hover_before = 0.5;
  f.flight = fly_square(sitl, fo);
  if (hitl) f.report = f.hitl->finish();
  return f;
}

// A shorter flight for the upload test: arm, take off in position mode, then `hold_s` in the neural mode
// holding where it entered (the policy flies it), and the end of the run in the air. False, with *why,
// when a step was refused or the neural mode did not hold to the end.
struct HoldFlight {
  std::unique_ptr<Sitl> sitl;
  std::unique_ptr<Hitl> hitl;
  std::vector<std::vector<float>> applied;
  uint64_t neural_steps = 0;                        // simulator steps flown in the neural mode
  std::vector<std::array<float, 15>> observations;  // the board's neural module: each step's observation
  std::string failure;
  HitlReport report;
};

HoldFlight fly_neural_hold(const HitlOptions* hitl, const std::string& policy, double hold_s) {
  HoldFlight f;
  const PreparedController prepared = make_twin(f.sitl, policy);
  Sitl& sitl = *f.sitl;
  const int neural = sitl.commander().mode_id(prepared.flight_mode.c_str());
  uint32_t seen = 0;
  sitl.add_step_observer([&f, &sitl, neural, seen](const Sitl& s) mutable {
    f.applied.push_back(s.applied_commands());
    if (sitl.topics().vehicle_status.latest().nav_state == neural) ++f.neural_steps;
    const auto& nc = sitl.topics().neural_control;
    if (nc.generation() == seen) return;
    seen = nc.generation();
    std::array<float, 15> obs;
    std::memcpy(obs.data(), nc.latest().observation, sizeof nc.latest().observation);
    f.observations.push_back(obs);
  });
  if (hitl) {
    f.hitl = std::make_unique<Hitl>(sitl, *hitl);
    f.hitl->start();
  }
  using C = msg::vehicle_command_s;
  const auto accepted = [](const msg::vehicle_command_ack_s& a) {
    return a.result == msg::vehicle_command_ack_s::kAccepted;
  };
  sitl.run_for(0.5);
  if (!accepted(sitl.command(C::kComponentArmDisarm, 1.f)))
    f.failure = "arming refused";
  else if (!accepted(sitl.command(C::kNavTakeoff, 0, 0, 1.f)))
    f.failure = "takeoff refused";
  else if (!sitl.run_until([&] { return sitl.commander().current_mode() == commander::Commander::kPositionMode; },
                           20.0))
    f.failure = "takeoff did not end within 20 s";
  else if (sitl.run_for(0.3), !accepted(sitl.set_mode(prepared.flight_mode)))
    f.failure = "the neural mode refused entry";
  else if (sitl.run_for(hold_s), sitl.topics().vehicle_status.latest().nav_state != neural)
    f.failure = "the neural mode did not hold (a failsafe?)";
  if (hitl) f.report = f.hitl->finish();
  return f;
}

template <class A, class B>
double worst_thrust_diff(const A& a, const B& b, size_t* worst_step = nullptr) {
  const float k = a.sitl->params().get(a.sitl->params().find("THR_MDL_FAC"));
  double worst = 0;
  for (size_t i = 0; i < a.applied.size() && i < b.applied.size(); ++i)
    for (size_t j = 0; j < a.applied[i].size(); ++j) {
      const double d = std::fabs(core::command_to_thrust_fraction(a.applied[i][j], k) -
                                 core::command_to_thrust_fraction(b.applied[i][j], k));
      if (d > worst) {
        worst = d;
        if (worst_step) *worst_step = i;
      }
    }
  return worst;
}

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string sha256_hex(const std::vector<uint8_t>& b) {
  uint8_t d[core::Sha256::kDigestBytes];
  core::Sha256::hash(b.data(), b.size(), d);
  std::string h;
  char x[3];
  for (uint8_t v : d) std::snprintf(x, sizeof x, "%02x", v), h += x;
  return h;
}

// The image's logged strings, one a line.
std::string logged_strings(const std::string& ulog_file) {
  std::string all;
  const ulog::Log log = ulog::Log::read_file(ulog_file);
  for (const auto& s : log.logged_strings()) all += s.text + "\n";
  return all;
}

// nnfc's x500 policy quantized to int8 as `nnfc export --int8` does (the hybrid scheme: first layer float,
// QUANTIZE, int8 layers), calibrated on `observations`: a policy the image was not built with that flies.
// Activation ranges from the 0.92 quantile instead of the export's 0.999: finer steps, so that a short
// hold passes near more rounding boundaries (fused_order_changes below).
std::vector<uint8_t> int8_policy(const std::vector<std::array<float, 15>>& observations) {
  const std::vector<uint8_t> file = read_bytes(source("models/x500_ppo.tflite"));
  const exporter::Network net = exporter::network_from_tflite(file, "models/x500_ppo.tflite");
  std::vector<std::vector<float>> calibration;
  for (const auto& o : observations) calibration.emplace_back(o.begin(), o.end());
  exporter::QuantizeOptions options = exporter::QuantizeOptions::flight_quality();
  options.activation_range_quantile = 0.92;
  return exporter::write_tflite(exporter::quantize(net, calibration, options));
}

// Observations on which the policy's output changes when its float layers before a QUANTIZE (the
// int8 export's first layer) are summed as the Cortex-M7's float kernel sums (from the bias, one fused
// multiply-add per weight; kernels_m7.cpp) instead of in the portable order the SITL board uses: the
// steps where an image running those layers with its fast kernel would leave its SITL twin. The rest of
// the plan runs the engine's own steps.
size_t fused_order_changes(const std::vector<uint8_t>& policy, const std::vector<std::array<float, 15>>& observations) {
  struct alignas(nn::kArenaAlign) Block {
    uint8_t b[nn::kArenaAlign];
  };
  std::vector<Block> copy(policy.size() / sizeof(Block) + 1), arena_storage(1024);
  std::memcpy(copy.data(), policy.data(), policy.size());
  uint8_t* arena = arena_storage.data()->b;
  const auto m_storage = std::make_unique<nn::Model>();
  nn::Model& m = *m_storage;
  nn::Interpreter interp;
  if (m.open(copy.data(), policy.size()) != nn::Status::kOk ||
      interp.init(m, arena, arena_storage.size() * sizeof(Block)) != nn::Status::kOk || m.input(0).num_elements != 15)
    return 0;
  const auto at = [&](int16_t t) -> float* {
    const nn::TensorInfo& ti = m.tensor(size_t(t));
    return ti.data ? reinterpret_cast<float*>(const_cast<uint8_t*>(ti.data))
                   : reinterpret_cast<float*>(arena + ti.arena_offset);
  };
  size_t changes = 0;
  for (const auto& x : observations) {
    std::memcpy(interp.input_f32(0), x.data(), sizeof(float) * 15);
    interp.invoke();
    std::vector<float> portable(interp.output_f32(0), interp.output_f32(0) + m.output(0).num_elements);
    std::memcpy(interp.input_f32(0), x.data(), sizeof(float) * 15);
    for (size_t k = 0; k < m.num_steps(); ++k) {
      const nn::detail::Step& st = m.step(k);
      if (st.run != nn::detail::run_fc_f32_reference) {
        st.run(m, st, arena);
        continue;
      }
      const float *in = at(st.a), *w = at(st.b), *bias = st.c >= 0 ? at(st.c) : nullptr;
      float* y = at(st.out);
      for (int b = 0; b < st.batches; ++b)
        for (int o = 0; o < st.out_dim; ++o) {
          float acc = bias ? bias[o] : 0.f;
          for (int i = 0; i < st.in_dim; ++i) acc = std::fma(in[b * st.in_dim + i], w[o * st.in_dim + i], acc);
          y[b * st.out_dim + o] = acc < st.lo ? st.lo : (acc > st.hi ? st.hi : acc);
        }
    }
    changes += std::memcmp(portable.data(), interp.output_f32(0), portable.size() * sizeof(float)) != 0;
  }
  return changes;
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
  // Before it, two uploads the image refuses, so that its compiled-in policy flies (the match with SITL
  // below says so): a corrupted file (not a TFLite flatbuffer: its identifier overwritten) and one too
  // big for the image's 64 KiB slot.
  PolicyUploadResult corrupted, too_big;
  const Flight hitl = fly(&o, 0.4, "", [&](Hitl& h) {
    std::vector<uint8_t> bad = read_bytes(source("models/x500_ppo.tflite"));
    std::memcpy(bad.data() + 4, "XXXX", 4);
    corrupted = h.upload_policy(bad, "corrupted.tflite");
    std::vector<uint8_t> big = read_bytes(source("models/x500_ppo.tflite"));
    big.resize(64 * 1024 + 1, 0);
    too_big = h.upload_policy(big, "too_big.tflite");
  });
  EXPECT_FALSE(corrupted.accepted);
  EXPECT_EQ(corrupted.result, 2);  // MAV_RESULT_DENIED
  EXPECT_TRUE(corrupted.ftp_error.empty()) << corrupted.ftp_error;
  EXPECT_NE(corrupted.text.find("policy switch refused: corrupted.tflite: "), std::string::npos) << corrupted.text;
  EXPECT_FALSE(too_big.accepted);
  EXPECT_EQ(too_big.result, -1);  // never switched: FTP refused the write
  EXPECT_NE(too_big.ftp_error.find("errno 28"), std::string::npos) << too_big.ftp_error;  // ENOSPC
  EXPECT_NE(too_big.text.find("does not fit the upload slot (65536 bytes)"), std::string::npos) << too_big.text;
  std::printf("refused uploads: \"%s\"; \"%s\" (%s)\n", corrupted.text.c_str(), too_big.text.c_str(),
              too_big.ftp_error.c_str());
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
  std::printf(
      "HITL: %llu control steps, max thrust difference %.3g vs SITL, %.3g vs the board beside it; "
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
  // It says which policy flew, and what it refused.
  const std::string strings = logged_strings(o.log_file);
  EXPECT_NE(
      strings.find("[neural] policy compiled-in: sha256 " + sha256_hex(read_bytes(source("models/x500_ppo.tflite")))),
      std::string::npos)
      << strings;
  EXPECT_NE(strings.find("[neural] uploaded policy corrupted.tflite refused: "), std::string::npos) << strings;
}

TEST_F(HitlTest, FliesAnUploadedPolicyStepByStepWithItsSitlTwin) {
  // A policy the image was not built with, uploaded over its UART before the flight (as `nnfc fly --hitl
  // --policy F`); the SITL board beside it flies the same file. An int8 one (float first layer, then
  // QUANTIZE): there the M7 must compute what its twin does bit for bit, as one rounding step of
  // difference before the QUANTIZE is a whole quantum after it. A short flight: take off, 1.5 s in the
  // neural mode.
  const double hold_s = 1.5;
  const HoldFlight built_in = fly_neural_hold(nullptr, "", hold_s);
  ASSERT_EQ(built_in.failure, "");
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "nnfc_hitl_x500_int8.tflite";
  const std::vector<uint8_t> policy = int8_policy(built_in.observations);
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(policy.data()), std::streamsize(policy.size()));
  // The file changes the flight: SITL with it against SITL with the compiled-in policy.
  const HoldFlight twin = fly_neural_hold(nullptr, file.string(), hold_s);
  ASSERT_EQ(twin.failure, "");
  const double changed = worst_thrust_diff(built_in, twin);
  EXPECT_GT(changed, 1e-3) << "the int8 policy flies like the compiled-in one: the test would prove nothing";
  // ... and it comes close enough to the int8 rounding boundaries that on some steps a first layer summed
  // in another order (the M7 kernel's fused multiply-adds) changes the policy's output.
  const size_t changes = fused_order_changes(policy, twin.observations);
  EXPECT_GT(changes, 0u) << "no step where the first layer's sum order matters: the test would not see it";
  HitlOptions o;
  o.image = image();
  o.policy = file.string();
  o.log_file = (std::filesystem::temp_directory_path() / "nnfc_hitl_upload_test.ulg").string();
  const HoldFlight hitl = fly_neural_hold(&o, file.string(), hold_s);
  const HitlReport& r = hitl.report;
  EXPECT_NE(
      r.policy_switch.find("policy switched: nnfc_hitl_x500_int8.tflite, sha256 " + sha256_hex(policy).substr(0, 16)),
      std::string::npos)
      << r.policy_switch;
  EXPECT_EQ(hitl.failure, "");
  EXPECT_GT(hitl.neural_steps, 1000u);  // 1.5 s at the simulator's rate: the uploaded policy flew
  EXPECT_EQ(r.mode_mismatches, 0u);
  EXPECT_EQ(r.publish_mismatches, 0u);
  EXPECT_GT(r.compared, 1000u);
  EXPECT_LT(r.max_thrust_diff, 1e-5) << "the image does not fly the uploaded policy";
  size_t worst_step = 0;
  ASSERT_EQ(hitl.applied.size(), twin.applied.size());
  const double worst = worst_thrust_diff(hitl, twin, &worst_step);
  EXPECT_LT(worst, 1e-5) << "at step " << worst_step;
  // The image's ULog names the policy that flew: the uploaded file's SHA-256 and its metadata.
  const std::string strings = logged_strings(o.log_file);
  EXPECT_NE(strings.find("[neural] policy nnfc_hitl_x500_int8.tflite: sha256 " + sha256_hex(policy) + ", " +
                         std::to_string(policy.size()) + " bytes, metadata {"),
            std::string::npos)
      << strings;
  const size_t stack_at = r.console.find("flight_stack_bytes=");
  ASSERT_NE(stack_at, std::string::npos) << r.console;
  const unsigned long stack = std::strtoul(r.console.c_str() + stack_at + 19, nullptr, 10);
  EXPECT_LT(stack, 16u * 1024);  // the verifier's scratch fits the image's stack, with room left
  EXPECT_EQ(r.policy_switch_insn.n, 1u);
  EXPECT_GT(r.policy_switch_insn.max, 1000u);  // the image did verify a file
  std::printf(
      "HITL with an uploaded policy: upload %.1f s wall, verified and switched in %llu instructions, %llu control "
      "steps (%llu simulator steps in the neural "
      "mode), max thrust difference %.3g vs its SITL twin (%.3g vs the compiled-in policy; %zu of its %zu steps "
      "where a fused-multiply-add first layer would change the output); stack %lu B; %.1f s wall\n",
      r.policy_upload_wall_s, static_cast<unsigned long long>(r.policy_switch_insn.max),
      static_cast<unsigned long long>(r.control_steps), static_cast<unsigned long long>(hitl.neural_steps), worst,
      changed, changes, twin.observations.size(), stack, r.wall_s);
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
  o.image = std::filesystem::path(image()).parent_path().parent_path().parent_path().parent_path() /
            "tests/m7/m7_selftest.elf";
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
