// The neural mode in SITL with the x500: the Aerial Gym policy flies the square; mode switch round
// trips; each failsafe injected in flight returns to position mode within one control step and the
// vehicle recovers without touching the ground.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "modules/neural_control/inference_cost.h"
#include "policies.h"
#include "sim/robot_config.h"
#include "sitl/neural_controller.h"
#include "sitl/param_file.h"
#include "sitl/sitl.h"
#include "sitl/square_flight.h"

namespace nc = nnfc::neural_control;
namespace nt = nnfc::neural_test;
namespace sitl = nnfc::sitl;
namespace msg = nnfc::msg;
using nnfc::commander::Commander;

namespace {

std::string source(const std::string& rel) { return std::string(NNFC_SOURCE_DIR) + "/" + rel; }

struct Flight {
  nnfc::sim::RobotConfig robot = nnfc::sim::load_robot_config(source("configs/robots/x500.yaml"));
  std::unique_ptr<sitl::Sitl> sim;
  std::shared_ptr<nc::NeuralSitl> neural;
  double gyro_period = 1.0 / 650.0;

  explicit Flight(const std::string& policy_file = "", uint64_t seed = 1, const nnfc::sim::ParamScales& scales = {}) {
    sitl::SitlOptions o;
    o.seed = seed;
    o.vehicle_scales = scales;
    sim = std::make_unique<sitl::Sitl>(robot, o);
    sitl::load_param_file(source("configs/params/x500.yaml"), sim->params());
    sitl::load_param_file(source("configs/missions/square.yaml"), sim->params());
    neural = nc::add_neural_controller(*sim, policy_file);
  }
  bool ok(const msg::vehicle_command_ack_s& a) { return a.result == msg::vehicle_command_ack_s::kAccepted; }
  // Arm, take off to 1 m, settle in position mode.
  void take_off() {
    sim->run_for(0.5);
    ASSERT_TRUE(ok(sim->command(msg::vehicle_command_s::kComponentArmDisarm, 1)));
    ASSERT_TRUE(ok(sim->command(msg::vehicle_command_s::kNavTakeoff, 0, 0, 1.f)));
    ASSERT_TRUE(sim->run_until([&] { return sim->commander().current_mode() == Commander::kPositionMode; }, 10));
    sim->run_for(2.0);
    ASSERT_NEAR(-sim->vehicle().state().position.z(), 1.0, 0.1);
  }
  double altitude() const { return -sim->vehicle().state().position.z(); }
  int mode() const { return sim->commander().current_mode(); }
};

// Watches every SITL step for the first fault and for the switch to position mode; also the lowest
// altitude and ground contact after the fault.
struct FaultWatch {
  double fault_time = -1, switch_time = -1, min_alt = 1e9;
  uint64_t neural_steps_at_switch = 0;
  bool ground = false, mc_motors_after_switch = false;
  uint32_t motors_gen_at_switch = 0;
  std::string reason;
  void attach(Flight& f) {
    f.sim->add_step_observer([this, &f](const sitl::Sitl& s) {
      const double t = s.time();
      if (fault_time < 0 && f.neural->module->fault() != nc::Fault::kNone) fault_time = t;
      if (fault_time >= 0) {
        min_alt = std::min(min_alt, -double(s.vehicle().state().position.z()));
        ground = ground || s.vehicle().on_ground() || s.vehicle().crashed();
      }
      auto& sim = *f.sim;
      if (fault_time >= 0 && switch_time < 0 && sim.commander().current_mode() == Commander::kPositionMode) {
        switch_time = t;
        reason = sim.topics().vehicle_status.latest().failsafe_reason;
        neural_steps_at_switch = f.neural->module->steps();
        motors_gen_at_switch = sim.topics().actuator_motors.generation();
      }
      if (switch_time >= 0 && t > switch_time && sim.topics().actuator_motors.generation() != motors_gen_at_switch &&
          f.neural->module->steps() == neural_steps_at_switch)
        mc_motors_after_switch = true;
    });
  }
};

void expect_failsafe_recovery(Flight& f, FaultWatch& w, nc::Fault want, double hold_target_alt = 1.0) {
  f.sim->run_for(6.0);
  ASSERT_GE(w.fault_time, 0) << "no fault";
  EXPECT_EQ(f.neural->module->fault(), want) << nc::fault_reason(f.neural->module->fault());
  ASSERT_GE(w.switch_time, 0) << "never back in position mode";
  // Within one control step (one gyro period) of the step that found the fault.
  EXPECT_LE(w.switch_time - w.fault_time, f.gyro_period + 1e-6);
  EXPECT_EQ(w.reason, nc::fault_reason(want));
  EXPECT_TRUE(f.sim->topics().vehicle_status.latest().failsafe);
  EXPECT_TRUE(w.mc_motors_after_switch) << "mc_control drives the motors after the switch";
  EXPECT_FALSE(w.ground) << "touched the ground";
  EXPECT_GT(w.min_alt, 0.2);
  EXPECT_EQ(f.mode(), Commander::kPositionMode);
  EXPECT_TRUE(f.sim->commander().armed());
  if (std::isfinite(hold_target_alt)) {
    EXPECT_NEAR(f.altitude(), hold_target_alt, 0.3) << "position mode holds again";
  }
  EXPECT_LT(f.sim->vehicle().state().velocity.norm(), 0.3) << "settled";
}

}  // namespace

TEST(NeuralSitl, AerialGymX500PolicyFliesTheSquare) {
  Flight neural_flight(nt::px4_x500_policy_path());
  sitl::SquareFlightOptions o;
  o.flight_mode = "neural";
  sitl::SquareFlight nf = sitl::fly_square(*neural_flight.sim, o);

  Flight classical_flight;
  o.flight_mode = "offboard";
  sitl::SquareFlight cf = sitl::fly_square(*classical_flight.sim, o);

  std::printf(
      "square RMSE: neural (PX4 X500 policy) %.3f m (max %.3f), classical cascade %.3f m (max %.3f); "
      "neural inference %d us (last step)\n",
      nf.summary.rmse, nf.summary.max_error, cf.summary.rmse, cf.summary.max_error,
      neural_flight.neural->module->last_report().inference_time);
  EXPECT_TRUE(nf.summary.completed) << nf.summary.failure;
  EXPECT_FALSE(nf.summary.crashed);
  EXPECT_EQ(nf.summary.failsafes, 0);
  EXPECT_GT(neural_flight.neural->module->steps(), 6u * 5u * 600u) << "the policy flew the whole square";
  EXPECT_LT(nf.summary.rmse, 0.5);
  EXPECT_TRUE(cf.summary.completed) << cf.summary.failure;
}

// A vehicle 20% heavier than the airframe the firmware believes: the estimator's hover thrust estimate
// finds 1/1.2 while the cascade takes off, and the neural module's newtons, scaled by it, hold the
// square's first corner as on the model vehicle. With the estimator off (HTE_TAU 0) the policy sags.
TEST(NeuralSitl, HoverThrustEstimateFliesAHeavierVehicleAsTheModelOne) {
  nnfc::sim::ParamScales heavier;
  heavier.mass = 1.2;
  double hover_error[2] = {0, 0};
  for (const bool on : {true, false}) {
    Flight f("", 1, heavier);
    if (!on) {
      ASSERT_EQ(f.sim->params().set("HTE_TAU", 0.f), nnfc::core::ParamResult::Ok);
    }
    double ratio_in_neural = NAN, ratio_armed = NAN;
    f.sim->add_step_observer([&](const sitl::Sitl&) {
      const auto& hte = f.sim->topics().hover_thrust_estimate;
      if (!hte.published()) return;
      if (f.mode() == f.neural->mode_id) ratio_in_neural = hte.latest().thrust_ratio;
      if (f.sim->commander().armed()) ratio_armed = hte.latest().thrust_ratio;
    });
    sitl::SquareFlightOptions o;
    o.flight_mode = "neural";
    const sitl::SquareFlight nf = sitl::fly_square(*f.sim, o);
    ASSERT_TRUE(nf.summary.completed) << nf.summary.failure;
    EXPECT_EQ(nf.summary.failsafes, 0);
    hover_error[on ? 0 : 1] = nf.summary.hover_error;
    if (on) {
      EXPECT_NEAR(ratio_in_neural, 1 / 1.2, 0.01) << "the estimate while the neural mode flew";
      EXPECT_DOUBLE_EQ(nf.summary.thrust_ratio, ratio_in_neural) << "the flight's summary reports it";
      EXPECT_TRUE(nf.summary.thrust_ratio_valid);
      // Still the vehicle's at the last armed step: the ground's push at touchdown is not taken for thrust.
      EXPECT_NEAR(ratio_armed, 1 / 1.2, 0.01);
      // Disarmed after the landing: back to 1, not valid.
      EXPECT_FALSE(f.sim->commander().armed());
      EXPECT_FLOAT_EQ(f.sim->topics().hover_thrust_estimate.latest().thrust_ratio, 1.f);
      EXPECT_FALSE(f.sim->topics().hover_thrust_estimate.latest().valid);
    } else {
      EXPECT_FLOAT_EQ(ratio_in_neural, 1.f);
      EXPECT_FALSE(nf.summary.thrust_ratio_valid);
    }
  }
  // The model vehicle, as the policy hovers it (its own few mm to cm of steady error).
  Flight model("", 1);
  sitl::SquareFlightOptions o;
  o.flight_mode = "neural";
  const sitl::SquareFlight mf = sitl::fly_square(*model.sim, o);
  ASSERT_TRUE(mf.summary.completed) << mf.summary.failure;
  std::printf("hover error: model vehicle %.4f m; heavier vehicle, estimate on %.4f m, off %.4f m\n",
              mf.summary.hover_error, hover_error[0], hover_error[1]);
  EXPECT_NEAR(hover_error[0], mf.summary.hover_error, 0.004);
  EXPECT_GT(hover_error[1], hover_error[0] + 0.008);
}

// A steady push (1.5 N north, 1 N east: a breeze on the x500) in the neural mode's hold, with the
// parameters given set before take-off: the mean horizontal offset from the hold point over 2 s, after 4 s,
// and the mean distance of the envelope's predicted stop from the setpoint over those 2 s.
namespace {
struct Pushed {
  double offset = 0, stop_error = 0;
};
Pushed push_offset(std::initializer_list<std::pair<const char*, float>> params,
                   const Eigen::Vector3f& push = {1.5f, 1.0f, 0.f}, bool check_estimate = true) {
  Flight f;
  for (const auto& [name, value] : params) EXPECT_EQ(f.sim->params().set(name, value), nnfc::core::ParamResult::Ok);
  f.take_off();
  EXPECT_TRUE(f.ok(f.sim->set_mode("neural")));
  const auto hold = f.sim->vehicle().state().position;
  f.sim->vehicle().set_external_wrench(push, {0, 0, 0});
  f.sim->run_for(4.0);
  double sum = 0, stop = 0;
  int n = 0;
  f.sim->add_step_observer([&](const sitl::Sitl& s) {
    sum += (s.vehicle().state().position - hold).head<2>().norm();
    stop += std::sqrt(f.neural->module->envelope().figures().stop_error_sq);
    ++n;
  });
  f.sim->run_for(2.0);
  EXPECT_EQ(f.mode(), f.neural->mode_id);
  EXPECT_EQ(f.neural->module->fault(), nc::Fault::kNone);
  const msg::external_force_estimate_s& e = f.sim->topics().external_force_estimate.latest();
  EXPECT_TRUE(e.valid);
  if (check_estimate) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(e.force[i], push[i], 0.2) << i;
  }
  return {sum / n, stop / n};
}
}  // namespace

// The estimator's external force estimate finds the push, and the policy leans into it with the stiffness
// its metadata declares (x500_ppo: extf_k 10, NN_EXTF_K's default -1) and keeps its point instead of being
// blown off it (NN_EXTF_K 0).
TEST(NeuralSitl, LeansIntoAnExternalForceAsItsPolicyDeclares) {
  {
    Flight f;
    EXPECT_FLOAT_EQ(f.neural->module->policy().extf_k, 10.f) << "the default policy, x500_ppo";
    EXPECT_FLOAT_EQ(f.neural->module->policy().extf_tilt, 0.f) << "x500_ppo declares no tilt";
  }
  const double off = push_offset({{"NN_EXTF_K", 0.f}}).offset, lean = push_offset({}).offset;
  std::printf("1.8 N push, mean offset from the hold point: %.3f m, leaning into it (the policy's k) %.3f m\n", off,
              lean);
  EXPECT_GT(off, 0.07);
  EXPECT_LT(lean, off / 4);
}

// The lean off and the tilt on (NN_EXTF_TILT 1): the policy sees itself level when it is tilted against the
// push, and keeps its point too.
TEST(NeuralSitl, TiltsIntoAnExternalForceWhenAsked) {
  const double off = push_offset({{"NN_EXTF_K", 0.f}}).offset;
  const Pushed tilt = push_offset({{"NN_EXTF_K", 0.f}, {"NN_EXTF_TILT", 1.f}});
  std::printf(
      "1.8 N push, mean offset from the hold point: %.3f m, tilting into it %.3f m (predicted stop %.3f m off)\n", off,
      tilt.offset, tilt.stop_error);
  EXPECT_GT(off, 0.07);
  EXPECT_LT(tilt.offset, off / 4);
  // The envelope's prediction knows the push too (the module hands it the estimate): held in place against
  // 4 N (14 deg of tilt), the vehicle is not predicted to run off along its tilt. (The estimate is off by
  // 0.9 N there: the hover thrust estimator takes the push's share along body z, F sin(tilt), for thrust.)
  const Pushed strong = push_offset({{"NN_EXTF_K", 0.f}, {"NN_EXTF_TILT", 1.f}}, {4.f, 0.f, 0.f}, false);
  std::printf("4 N push, tilting into it: %.3f m off, predicted stop %.3f m off\n", strong.offset, strong.stop_error);
  EXPECT_LT(strong.offset, 0.03);
  EXPECT_LT(strong.stop_error, 0.03);
}

TEST(NeuralSitl, ModeSwitchRoundTrips) {
  Flight f;  // compiled-in default policy
  f.take_off();
  const int neural = f.neural->mode_id;
  for (int round = 0; round < 3; ++round) {
    const uint64_t before = f.neural->module->steps();
    ASSERT_TRUE(f.ok(f.sim->set_mode("neural"))) << f.sim->set_mode("neural").reason;
    f.sim->run_for(2.0);
    EXPECT_EQ(f.mode(), neural);
    EXPECT_EQ(f.sim->topics().vehicle_status.latest().nav_state, neural);
    EXPECT_STREQ(f.sim->topics().vehicle_status.latest().nav_state_name, "neural");
    EXPECT_GT(f.neural->module->steps(), before + 1200) << "about 650 steps per second";
    EXPECT_EQ(f.neural->module->fault(), nc::Fault::kNone);
    EXPECT_NEAR(f.altitude(), 1.0, 0.3);
    ASSERT_TRUE(f.ok(f.sim->set_mode("position")));
    const uint64_t at_switch = f.neural->module->steps();
    f.sim->run_for(1.0);
    EXPECT_EQ(f.neural->module->steps(), at_switch) << "silent outside its mode";
    EXPECT_FALSE(f.sim->topics().vehicle_status.latest().failsafe);
    EXPECT_NEAR(f.altitude(), 1.0, 0.3);
  }
}

TEST(NeuralSitl, EntryRefusedWithoutVerifiedModelOrOnTheGround) {
  Flight f;
  // Disarmed: the neural mode cannot be selected.
  EXPECT_FALSE(f.ok(f.sim->set_mode("neural")));
  EXPECT_THROW(nc::add_neural_controller(*f.sim, "/nonexistent/policy.tflite"), std::runtime_error);
  const std::string bad = ::testing::TempDir() + "/neural_bad_shape.tflite";
  {
    nt::AlignedBlob b = nt::shaped_policy(15, 6);
    std::FILE* out = std::fopen(bad.c_str(), "wb");
    std::fwrite(b.data, 1, b.size, out);
    std::fclose(out);
  }
  try {
    nc::add_neural_controller(*f.sim, bad);
    ADD_FAILURE() << "a 15 -> 6 policy was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("output"), std::string::npos) << e.what();
  }
}

TEST(NeuralSitl, CommanderRefusesModeWithoutVerifiedModel) {
  Flight f;
  // A second module and mode whose model never verified: the commander must refuse the switch, with
  // the reason the module gave on mode_status.
  nc::NeuralControl unloaded(f.sim->context());
  ASSERT_TRUE(unloaded.init());
  nt::AlignedBlob bad = nt::shaped_policy(15, 6);
  EXPECT_FALSE(unloaded.load_model(bad.data, bad.size));
  const int id = f.sim->commander().register_external_mode("nn_unverified");
  ASSERT_GE(id, 0);
  EXPECT_EQ(f.sim->commander().register_external_mode("nn_unverified"), -1) << "one name once";
  unloaded.set_mode_id(id);
  f.take_off();
  msg::vehicle_command_ack_s a = f.sim->set_mode("nn_unverified");
  EXPECT_EQ(a.result, msg::vehicle_command_ack_s::kDenied);
  EXPECT_STREQ(a.reason, "no verified policy model loaded");
  EXPECT_EQ(f.mode(), Commander::kPositionMode);
  // The verified one is accepted.
  EXPECT_TRUE(f.ok(f.sim->set_mode("neural")));
}

TEST(NeuralSitl, FailsafeNanPolicy) {
  const std::string path = ::testing::TempDir() + "/neural_nan.tflite";
  {
    nt::AlignedBlob b = nt::nan_policy();
    std::FILE* out = std::fopen(path.c_str(), "wb");
    std::fwrite(b.data, 1, b.size, out);
    std::fclose(out);
  }
  Flight f(path);
  f.take_off();
  FaultWatch w;
  w.attach(f);
  ASSERT_TRUE(f.ok(f.sim->set_mode("neural")));
  expect_failsafe_recovery(f, w, nc::Fault::kNonFiniteOutput);
}

TEST(NeuralSitl, FailsafeFullThrustPolicy) {
  const std::string path = ::testing::TempDir() + "/neural_full.tflite";
  {
    nt::AlignedBlob b = nt::constant_policy({1, 1, 1, 1});
    std::FILE* out = std::fopen(path.c_str(), "wb");
    std::fwrite(b.data, 1, b.size, out);
    std::fclose(out);
  }
  Flight f(path);
  f.take_off();
  FaultWatch w;
  w.attach(f);
  ASSERT_TRUE(f.ok(f.sim->set_mode("neural")));
  expect_failsafe_recovery(f, w, nc::Fault::kPositionErrorLimit, /*position mode holds where it took over*/ NAN);
}

TEST(NeuralSitl, FailsafeFrozenAttitude) {
  Flight f;
  f.take_off();
  ASSERT_TRUE(f.ok(f.sim->set_mode("neural")));
  f.sim->run_for(1.0);
  ASSERT_EQ(f.neural->module->fault(), nc::Fault::kNone);
  // Freeze vehicle_attitude for 80 ms: every estimator publish is overwritten at once with the last
  // value before the freeze (old timestamp), as a hung estimator output would look.
  struct Freezer final : nnfc::core::PublishCallback {
    nnfc::core::Topic<msg::vehicle_attitude_s>* topic = nullptr;
    msg::vehicle_attitude_s frozen{};
    bool active = false, inside = false;
    void on_publish() override {
      if (!active || inside) return;
      inside = true;
      topic->publish(frozen);
      inside = false;
    }
  } freezer;
  freezer.topic = &f.sim->topics().vehicle_attitude;
  freezer.frozen = freezer.topic->latest();
  ASSERT_TRUE(freezer.topic->register_callback(freezer));
  FaultWatch w;
  w.attach(f);
  freezer.active = true;
  const double t_freeze = f.sim->time();
  f.sim->run_for(0.08);
  freezer.active = false;
  freezer.topic->unregister_callback(freezer);
  expect_failsafe_recovery(f, w, nc::Fault::kStaleAttitude);
  EXPECT_GT(w.fault_time - t_freeze, 0.05 - 0.011) << "not before the attitude is 50 ms old";
  EXPECT_LT(w.fault_time - t_freeze, 0.05 + 0.011);
}

// In SITL the budget is judged on the target's modeled inference time (inference_cost.h), never on the
// host's: a host that is 1.5 ms slow on every clock read (preemption, a loaded CI machine) changes
// nothing, while a budget below the modeled time fails over.
TEST(NeuralSitl, InferenceBudgetIgnoresHostTiming) {
  Flight f;
  f.take_off();
  ASSERT_TRUE(f.ok(f.sim->set_mode("neural")));
  f.sim->run_for(0.5);
  ASSERT_EQ(f.neural->module->fault(), nc::Fault::kNone);
  const uint32_t modeled = f.neural->module->modeled_inference_us();
  ASSERT_GT(modeled, 0u);
  ASSERT_LT(modeled, 1000u) << "the default policy fits the default budget on the target";
  struct SlowClock final : nnfc::core::Clock {
    mutable uint64_t t = 0;
    uint64_t now_us() const override { return t += 1500; }
  } slow;
  f.neural->module->set_timing_clock(slow);
  f.sim->run_for(1.0);
  EXPECT_EQ(f.neural->module->fault(), nc::Fault::kNone);
  EXPECT_EQ(f.mode(), f.neural->mode_id);
  EXPECT_GE(f.neural->module->last_report().inference_time, 1500) << "the report still shows the measured time";
  f.neural->module->set_timing_clock(f.neural->cpu_clock);
}

// A policy switched in (the MAVLink upload) is judged on its own modeled time, not its predecessor's:
// a 15-4 network models far cheaper than the shipped 15-64-32-4.
TEST(NeuralSitl, ModeledInferenceTimeFollowsASwitchedPolicy) {
  const nt::AlignedBlob small = nt::constant_policy({0.f, 0.f, 0.f, 0.f});
  Flight f;
  const uint32_t shipped = f.neural->module->modeled_inference_us();
  ASSERT_EQ(shipped, nc::modeled_inference_us(f.neural->module->model()));
  nnfc::nn::Error e;
  ASSERT_TRUE(f.neural->module->switch_model(small.data, small.size, &e)) << e.message;
  EXPECT_EQ(f.neural->module->modeled_inference_us(), nc::modeled_inference_us(f.neural->module->model()));
  EXPECT_LT(f.neural->module->modeled_inference_us(), shipped / 2);
}

TEST(NeuralSitl, FailsafeInferenceOverModeledBudget) {
  Flight f;
  f.take_off();
  ASSERT_TRUE(f.ok(f.sim->set_mode("neural")));
  f.sim->run_for(1.0);
  ASSERT_EQ(f.neural->module->fault(), nc::Fault::kNone);
  FaultWatch w;
  w.attach(f);
  const uint32_t modeled = f.neural->module->modeled_inference_us();
  ASSERT_EQ(f.sim->params().set("NN_INF_BUDGET_US", float(modeled - 1)), nnfc::core::ParamResult::Ok);
  expect_failsafe_recovery(f, w, nc::Fault::kInferenceOverBudget);
}

// With the tilt the frame the policy holds level in turns while a push comes on; the rates it sees (the
// module's neural_control report) are the body's relative to that turn. With the tilt off, the gyro's.
TEST(NeuralSitl, SeesItsRatesRelativeToTheTiltsTurn) {
  auto most_gap = [](float tilt) {
    Flight f;
    EXPECT_EQ(f.sim->params().set("NN_EXTF_K", 0.f), nnfc::core::ParamResult::Ok);
    EXPECT_EQ(f.sim->params().set("NN_EXTF_TILT", tilt), nnfc::core::ParamResult::Ok);
    f.take_off();
    EXPECT_TRUE(f.ok(f.sim->set_mode("neural")));
    f.sim->run_for(1.0);
    float most = 0;
    f.sim->add_step_observer([&](const sitl::Sitl&) {
      const auto& report = f.sim->topics().neural_control.latest();
      const auto& gyro = f.sim->topics().vehicle_angular_velocity.latest();
      const float* o = report.observation + 12;  // the rates, in the policy's frame: compare their size
      const float seen = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
      const float body = std::sqrt(gyro.xyz[0] * gyro.xyz[0] + gyro.xyz[1] * gyro.xyz[1] + gyro.xyz[2] * gyro.xyz[2]);
      most = std::max(most, std::abs(seen - body));
    });
    f.sim->vehicle().set_external_wrench({3.f, 0.f, 0.f}, {0, 0, 0});
    f.sim->run_for(0.5);
    EXPECT_EQ(f.neural->module->fault(), nc::Fault::kNone);
    return most;
  };
  const float off = most_gap(0.f), on = most_gap(1.f);
  std::printf("a 3 N push coming on: rates seen vs the gyro's, up to %.5f rad/s apart (tilt off), %.4f (on)\n", off,
              on);
  EXPECT_LT(off, 1e-4f);
  EXPECT_GT(on, 0.05f);
}
