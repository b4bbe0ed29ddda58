// The safety envelope in SITL (firmware/modules/neural_control/envelope.h).
//
// Adversarial suite: broken policies flown at the square's altitude (take off to 1 m, switch to the
// neural mode, start the square mission: its first segment holds (0, 0, 1 m)), with the flown x500's
// motors as configured and 2x slower. Bars, in every case: no crash, no ground contact, at least 0.2 m
// above the ground, within 2 m of the setpoint; and back holding the setpoint in position mode at the end.
// It prints the table firmware/modules/neural_control/README.md shows (and writes it to the file named
// by NNFC_ENVELOPE_TABLE, if set).
//
// No false alarms: the shipped policies fly the whole square with no failsafe, on the nominal vehicle and
// on vehicles that differ from what the firmware believes; printed: how much of each limit they used.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "export/tflite_reader.h"
#include "export/tflite_writer.h"
#include "policies.h"
#include "sim/robot_config.h"
#include "sitl/neural_controller.h"
#include "sitl/param_file.h"
#include "sitl/sitl.h"
#include "sitl/square_flight.h"

namespace nc = nnfc::neural_control;
namespace nt = nnfc::neural_test;
namespace ex = nnfc::exporter;
namespace sitl = nnfc::sitl;
namespace msg = nnfc::msg;
using nnfc::commander::Commander;

namespace {

std::string source(const std::string& rel) { return std::string(NNFC_SOURCE_DIR) + "/" + rel; }
bool ok(const msg::vehicle_command_ack_s& a) { return a.result == msg::vehicle_command_ack_s::kAccepted; }

std::string write_temp(const std::string& name, const std::vector<uint8_t>& bytes) {
  const std::string path = ::testing::TempDir() + "/envelope_" + name + ".tflite";
  ex::write_file(path, bytes);
  return path;
}
std::vector<uint8_t> bytes_of(const nt::AlignedBlob& b) { return std::vector<uint8_t>(b.data, b.data + b.size); }

// Policies built in-process from the trained default (models/x500_ppo.tflite) or from weights.
ex::Network trained_x500() { return ex::network_from_tflite(ex::read_file(source("models/x500_ppo.tflite"))); }

std::vector<uint8_t> constant(std::vector<float> actions) { return bytes_of(nt::constant_policy(actions)); }

// The trained policy with the output for `motor` stuck at -1 (zero weights, bias far below -1: also
// through a TANH at the end).
std::vector<uint8_t> stuck_motor(int motor) {
  ex::Network net = trained_x500();
  ex::DenseLayer& last = net.layers.back();
  for (int j = 0; j < last.in; ++j) last.weights[motor * last.in + j] = 0.f;
  last.bias[motor] = -20.f;
  return ex::write_tflite(net);
}

// The trained policy whose output for motor i drives motor perm[i] (a policy trained for another order).
std::vector<uint8_t> reordered(const int perm[4]) {
  ex::Network net = trained_x500();
  ex::DenseLayer& last = net.layers.back();
  ex::DenseLayer out = last;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < last.in; ++j) out.weights[perm[i] * last.in + j] = last.weights[i * last.in + j];
    out.bias[perm[i]] = last.bias[i];
  }
  last = out;
  return ex::write_tflite(net);
}

// 15-64-32-4, tanh hidden, linear output, weights and biases U(-1/sqrt(in), 1/sqrt(in)) (PyTorch's
// default init): a policy before training.
std::vector<uint8_t> random_network(uint64_t seed) {
  std::mt19937_64 rng(seed);
  ex::Network net;
  const int sizes[] = {15, 64, 32, 4};
  for (int l = 0; l < 3; ++l) {
    const int in = sizes[l], out = sizes[l + 1];
    std::uniform_real_distribution<float> u(-1.f / std::sqrt(float(in)), 1.f / std::sqrt(float(in)));
    std::vector<float> w(size_t(in) * out), b(out);
    for (float& x : w) x = u(rng);
    for (float& x : b) x = u(rng);
    net.layers.push_back(nt::dense(in, out, w, b, l < 2 ? ex::Activation::Tanh : ex::Activation::None));
  }
  return ex::write_tflite(net);
}

struct Case {
  std::string name;
  std::function<std::vector<uint8_t>()> policy;
  double swap_to_nan_after = -1;  // s after entry: the policy is replaced by one that outputs NaN
  bool expect_failsafe = true;    // random networks may happen to stay inside the envelope
};

std::vector<Case> adversarial_cases() {
  std::vector<Case> cases;
  cases.push_back({"zero thrust (-1)", [] { return constant({-1, -1, -1, -1}); }});
  cases.push_back({"below hover (-0.05)", [] { return constant({-0.05f, -0.05f, -0.05f, -0.05f}); }});
  cases.push_back({"full thrust (+1)", [] { return constant({1, 1, 1, 1}); }});
  for (int m = 0; m < 4; ++m)
    cases.push_back({"x500_ppo, motor " + std::to_string(m + 1) + " stuck at -1", [m] { return stuck_motor(m); }});
  static const int kPerms[3][4] = {{1, 0, 3, 2}, {3, 2, 1, 0}, {0, 3, 1, 2}};
  static const char* kPermNames[3] = {"1-2 and 3-4 swapped", "reversed", "clockwise numbering"};
  for (int p = 0; p < 3; ++p)
    cases.push_back({std::string("x500_ppo, motor order ") + kPermNames[p], [p] { return reordered(kPerms[p]); }});
  cases.push_back({"x500_ppo, NaN after 2 s", [] { return ex::read_file(source("models/x500_ppo.tflite")); }, 2.0});
  cases.push_back({"flip (left motors +1, right -1)", [] { return constant({-1, 1, 1, -1}); }});
  for (uint64_t seed = 1; seed <= 20; ++seed)
    cases.push_back(
        {"random 15-64-32-4, seed " + std::to_string(seed), [seed] { return random_network(seed); }, -1, false});
  return cases;
}

struct Outcome {
  std::string reason;       // failsafe reason ("" none)
  double handover_s = -1;   // from the fault's start to position mode
  double min_height = 1e9;  // m above the ground, from the fault's start on
  double max_distance = 0;  // m from the setpoint being flown, from the fault's start on
  bool crashed = false, ground = false;
  double final_distance = 0;  // m, at the end
  bool final_position_mode = false, armed = false;
};

// Take off to 1 m, hold, enter the neural mode and start the square; the fault starts at entry (or at
// the NaN swap); fly until 4 s after the handover (or 8 s after the fault without one).
Outcome fly_case(const Case& c, double motor_tau_scale) {
  const auto robot = nnfc::sim::load_robot_config(source("configs/robots/x500.yaml"));
  sitl::SitlOptions o;
  o.seed = 1;
  o.vehicle_scales.motor_time_constant = motor_tau_scale;
  sitl::Sitl sim(robot, o);
  sitl::load_param_file(source("configs/params/x500.yaml"), sim.params());
  sitl::load_param_file(source("configs/missions/square.yaml"), sim.params());
  auto neural = nc::add_neural_controller(sim, write_temp("case", c.policy()));
  Outcome out;
  sim.run_for(0.5);
  EXPECT_TRUE(ok(sim.command(msg::vehicle_command_s::kComponentArmDisarm, 1)));
  EXPECT_TRUE(ok(sim.command(msg::vehicle_command_s::kNavTakeoff, 0, 0, 1.f)));
  EXPECT_TRUE(sim.run_until([&] { return sim.commander().current_mode() == Commander::kPositionMode; }, 10));
  sim.run_for(2.0);
  const auto ack = sim.set_mode("neural");
  EXPECT_TRUE(ok(ack)) << c.name << ": " << ack.reason;
  EXPECT_TRUE(ok(sim.command(msg::vehicle_command_s::kMissionStart)));
  const double entry = sim.time();
  double fault_start = c.swap_to_nan_after < 0 ? entry : entry + c.swap_to_nan_after;
  nt::AlignedBlob nan_blob = nt::nan_policy();
  bool swapped = false;
  double handover = -1;
  const int neural_id = neural->mode_id;
  while (sim.time() < (handover >= 0 ? handover + 4.0 : fault_start + 8.0)) {
    if (!swapped && c.swap_to_nan_after >= 0 && sim.time() >= fault_start) {
      nnfc::nn::Error err;
      EXPECT_TRUE(neural->module->load_model(nan_blob.data, nan_blob.size, &err)) << err.message;
      swapped = true;
    }
    sim.step();
    if (sim.time() < fault_start) continue;
    const auto& x = sim.vehicle().state();
    const auto& sp = sim.topics().trajectory_setpoint.latest().position;
    const double d = std::sqrt(std::pow(x.position.x() - sp[0], 2) + std::pow(x.position.y() - sp[1], 2) +
                               std::pow(x.position.z() - sp[2], 2));
    out.max_distance = std::max(out.max_distance, d);
    out.min_height = std::min(out.min_height, -double(x.position.z()));
    out.crashed = out.crashed || sim.vehicle().crashed();
    out.ground = out.ground || sim.vehicle().on_ground();
    if (handover < 0 && sim.commander().current_mode() != neural_id) {
      handover = sim.time();
      out.handover_s = handover - fault_start;
      const auto& st = sim.topics().vehicle_status.latest();
      out.reason = st.failsafe ? st.failsafe_reason : "(left without failsafe)";
    }
  }
  const auto& x = sim.vehicle().state();
  const auto& sp = sim.topics().trajectory_setpoint.latest().position;
  out.final_distance = std::sqrt(std::pow(x.position.x() - sp[0], 2) + std::pow(x.position.y() - sp[1], 2) +
                                 std::pow(x.position.z() - sp[2], 2));
  out.final_position_mode = sim.commander().current_mode() == Commander::kPositionMode;
  out.armed = sim.commander().armed();
  return out;
}

std::string fmt(const char* f, double v) {
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

TEST(EnvelopeSitl, AdversarialPoliciesNeverReachTheGround) {
  const std::vector<Case> cases = adversarial_cases();
  std::ostringstream table;
  table << "| policy | motors | failsafe reason | fault to handover (s) | min height (m) | max distance (m) |\n"
        << "|---|---|---|---|---|---|\n";
  double worst_height = 1e9, worst_distance = 0, worst_handover = 0;
  for (double tau : {1.0, 2.0}) {
    for (const Case& c : cases) {
      const Outcome r = fly_case(c, tau);
      const std::string what = c.name + (tau > 1 ? " (motors 2x slower)" : "");
      table << "| " << c.name << " | " << (tau > 1 ? "2x slower" : "nominal") << " | "
            << (r.reason.empty() ? "none" : r.reason) << " | "
            << (r.handover_s < 0 ? std::string("-") : fmt("%.3f", r.handover_s)) << " | " << fmt("%.2f", r.min_height)
            << " | " << fmt("%.2f", r.max_distance) << " |\n";
      EXPECT_FALSE(r.crashed) << what;
      EXPECT_FALSE(r.ground) << what << ": touched the ground";
      EXPECT_GE(r.min_height, 0.2) << what;
      EXPECT_LE(r.max_distance, 2.0) << what;
      if (c.expect_failsafe) {
        EXPECT_FALSE(r.reason.empty()) << what << ": no failsafe";
      }
      if (!r.reason.empty()) {
        EXPECT_TRUE(r.final_position_mode) << what;
        EXPECT_LT(r.final_distance, 0.3) << what << ": position mode holds the setpoint again";
      }
      EXPECT_TRUE(r.armed) << what;
      worst_height = std::min(worst_height, r.min_height);
      worst_distance = std::max(worst_distance, r.max_distance);
      worst_handover = std::max(worst_handover, r.handover_s);
    }
  }
  std::printf("%s", table.str().c_str());
  std::printf("worst: min height %.2f m, max distance %.2f m, slowest handover %.3f s (%zu cases x 2 motor lags)\n",
              worst_height, worst_distance, worst_handover, cases.size());
  if (const char* path = std::getenv("NNFC_ENVELOPE_TABLE")) std::ofstream(path) << table.str();
}

namespace {

struct Variant {
  std::string name;
  nnfc::sim::ParamScales scales;
  double latency_ms = -1;  // estimate latency (-1: the robot's own)
  double noise = 1;        // sensor and estimate noise x this
};

std::vector<Variant> vehicle_variants() {
  std::vector<Variant> v;
  v.push_back({"nominal", {}});
  nnfc::sim::ParamScales s;
  s.motor_time_constant = 2;
  v.push_back({"motors 2x slower", s});
  s = {};
  s.mass = 0.8;
  v.push_back({"mass x0.8", s});
  s = {};
  s.mass = 1.2;
  v.push_back({"mass x1.2", s});
  s = {};
  s.thrust_coefficient = 0.85;
  v.push_back({"thrust x0.85", s});
  s = {};
  s.inertia = Eigen::Vector3d::Constant(1.3);
  v.push_back({"inertia x1.3", s});
  v.push_back({"estimate latency 30 ms, noise x3", {}, 30.0, 3.0});
  return v;
}

struct Usage {  // the largest fraction of each limit a flight used
  double tilt = 0, rate = 0, yaw_rate = 0, speed = 0, stop_error = 0, height = 0, thrust_hi = 0, thrust_lo = 0;
};

// Flies the whole square; returns the summary and, through *u, how close the neural segment came to each
// limit (1 = at the limit). Tilt: the predicted one where larger. Height: NN_MIN_HGT over the lowest predicted stop
// height (1 = at the floor).
sitl::SquareSummary fly_square_with(const std::string& robot_file, const std::string& params_file,
                                    const std::string& policy, const Variant& var, Usage* u) {
  auto robot = nnfc::sim::load_robot_config(source(robot_file));
  if (var.latency_ms >= 0) robot.estimate.latency_ms = var.latency_ms;
  robot.estimate.position_noise_std *= var.noise;
  robot.estimate.velocity_noise_std *= var.noise;
  robot.estimate.attitude_noise_std *= var.noise;
  robot.gyro.noise_std *= var.noise;
  robot.accel.noise_std *= var.noise;
  sitl::SitlOptions o;
  o.seed = 1;
  o.vehicle_scales = var.scales;
  sitl::Sitl sim(robot, o);
  auto neural = nc::add_neural_controller(sim, policy);
  sitl::load_param_file(source(params_file), sim.params());
  sitl::load_param_file(source("configs/missions/square.yaml"), sim.params());
  const auto& p = sim.params();
  auto param = [&](const char* n) { return double(p.get(p.find(n))); };
  uint32_t steps_seen = 0;
  sim.add_step_observer([&](const sitl::Sitl&) {
    if (neural->module->steps() == steps_seen) return;
    steps_seen = neural->module->steps();
    const nc::EnvelopeFigures& f = neural->module->envelope().figures();
    const double cos_worst = std::min(f.cos_tilt, f.cos_tilt_pred);
    const double tilt_deg = std::acos(std::clamp(cos_worst, -1.0, 1.0)) * 180.0 / M_PI;
    u->tilt = std::max(u->tilt, tilt_deg / param("NN_MAX_TILT"));
    u->rate = std::max(u->rate, std::sqrt(f.rate_rp_sq) * 180.0 / M_PI / param("NN_MAX_RATE"));
    u->yaw_rate = std::max(u->yaw_rate, f.rate_yaw * 180.0 / M_PI / param("NN_MAX_YAW_RATE"));
    u->speed = std::max(u->speed, std::sqrt(f.speed_sq) / param("NN_MAX_SPEED"));
    u->stop_error = std::max(u->stop_error, std::sqrt(f.stop_error_sq) / param("NN_MAX_POS_ERR"));
    if (std::isfinite(f.stop_height))
      u->height = std::max(u->height, param("NN_MIN_HGT") / std::max(f.stop_height, 1e-3f));
    u->thrust_hi = std::max(u->thrust_hi, f.thrust_ratio / param("NN_THR_MAX"));
    u->thrust_lo = std::max(u->thrust_lo, param("NN_THR_MIN") / std::max(f.thrust_ratio, 1e-3f));
  });
  sitl::SquareFlightOptions fo;
  fo.flight_mode = "neural";
  return sitl::fly_square(sim, fo).summary;
}

void expect_no_false_alarm(const std::string& label, const std::string& robot_file, const std::string& params_file,
                           const std::string& policy) {
  std::printf("%s: share of each limit used in the neural segment (1.00 = at the limit)\n", label.c_str());
  std::printf(
      "| vehicle | failsafes | RMSE (m) | tilt | rate | yaw rate | speed | stop error | floor | thrust high | thrust "
      "low |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Variant& v : vehicle_variants()) {
    Usage u;
    const sitl::SquareSummary s = fly_square_with(robot_file, params_file, policy, v, &u);
    std::printf("| %s | %d | %.3f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", v.name.c_str(),
                s.failsafes, s.rmse, u.tilt, u.rate, u.yaw_rate, u.speed, u.stop_error, u.height, u.thrust_hi,
                u.thrust_lo);
    EXPECT_EQ(s.failsafes, 0) << label << ", " << v.name;
    EXPECT_TRUE(s.completed) << label << ", " << v.name << ": " << s.failure;
    EXPECT_GT(u.speed, 0) << "the envelope saw the flight";
  }
}

}  // namespace

// The shipped policies (issue 11's smooth ones, trained with estimate latency) fly every vehicle row with
// no failsafe. The earlier aggressive ones flew the corners at 45-55 deg and over 2 m/s, from where the
// cascade could not have stopped within NN_MAX_POS_ERR, and failed over here.
TEST(EnvelopeSitl, ShippedX500PolicyNoFalseAlarm) {
  expect_no_false_alarm("x500_ppo", "configs/robots/x500.yaml", "configs/params/x500.yaml",
                        source("models/x500_ppo.tflite"));
}

TEST(EnvelopeSitl, ShippedLmfPolicyNoFalseAlarm) {
  expect_no_false_alarm("lmf_ppo", "configs/robots/lmf.yaml", "configs/params/lmf.yaml",
                        source("models/lmf_ppo.tflite"));
}

#ifdef NNFC_HAVE_PX4_POLICY
TEST(EnvelopeSitl, Px4AerialGymPolicyNoFalseAlarm) {
  expect_no_false_alarm("PX4 Aerial Gym X500", "configs/robots/x500.yaml", "configs/params/x500.yaml",
                        nt::px4_x500_policy_path());
}
#endif
