// Batched stepping gives bitwise the same vehicles as stepping each one alone.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "sim/batch.h"
#include "sim/motor_model.h"
#include "sim/random.h"
#include "sim/vehicle.h"
#include "sim_test_util.h"

namespace nnfc::sim {
namespace {

RobotConfig noisy_x500() {
  RobotConfig r = load_robot_config(test::robot_path("x500"));  // with drag
  r.disturbance.force_std = 0.5;
  r.disturbance.torque_std = 0.02;
  r.disturbance.correlation_time = 0.3;
  return r;
}

Batch::State initial(int i) {
  Rng rng(99, static_cast<uint64_t>(i));
  Batch::State s;
  s.position = {static_cast<float>(rng.uniform(-2, 2)), static_cast<float>(rng.uniform(-2, 2)),
                static_cast<float>(rng.uniform(-3, -0.05))};
  s.velocity = {static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-1, 1)),
                static_cast<float>(rng.uniform(-1, 1))};
  s.attitude =
      Eigen::Quaternionf(static_cast<float>(rng.uniform(0.5, 1)), static_cast<float>(rng.uniform(-0.3, 0.3)),
                         static_cast<float>(rng.uniform(-0.3, 0.3)), static_cast<float>(rng.uniform(-0.3, 0.3)));
  s.angular_velocity = {static_cast<float>(rng.uniform(-2, 2)), static_cast<float>(rng.uniform(-2, 2)),
                        static_cast<float>(rng.uniform(-2, 2))};
  for (int j = 0; j < 4; ++j) s.rotor_speed[static_cast<size_t>(j)] = static_cast<float>(rng.uniform(300, 900));
  return s;
}
float command(int i, int j, int k) { return 0.3f + 0.3f * static_cast<float>(std::sin(0.05 * k + i + 0.7 * j)); }

bool same_bits(const Batch::State& a, const Batch::State& b) {
  return std::memcmp(a.position.data(), b.position.data(), sizeof(float) * 3) == 0 &&
         std::memcmp(a.velocity.data(), b.velocity.data(), sizeof(float) * 3) == 0 &&
         std::memcmp(a.attitude.coeffs().data(), b.attitude.coeffs().data(), sizeof(float) * 4) == 0 &&
         std::memcmp(a.angular_velocity.data(), b.angular_velocity.data(), sizeof(float) * 3) == 0 &&
         std::memcmp(a.rotor_speed.data(), b.rotor_speed.data(), sizeof(float) * kMaxMotors) == 0;
}

std::vector<Batch::State> run_batch(const RobotConfig& r, const SimOptions& o, int n, int threads, int steps,
                                    std::vector<uint8_t>* flags) {
  Batch b(r, n, o, threads);
  ScaleRanges ranges{0.2, 0.2, 0.15, 0.3};
  b.randomize_scales(ranges, 7);
  for (int i = 0; i < n; ++i) b.reset(i, initial(i));
  std::vector<float> cmds(static_cast<size_t>(n) * 4);
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 4; ++j) cmds[static_cast<size_t>(i * 4 + j)] = command(i, j, k);
    b.set_commands(cmds);
    b.step();
  }
  std::vector<Batch::State> out;
  for (int i = 0; i < n; ++i) {
    out.push_back(b.state(i));
    if (flags) flags->push_back(b.flags(i));
  }
  return out;
}

TEST(SimBatch, EqualsSingleVehiclesBitwise) {
  const RobotConfig r = noisy_x500();
  for (Integrator integ : {Integrator::kRk4, Integrator::kSemiImplicitEuler}) {
    SimOptions o;
    o.dt = 0.002;
    o.integrator = integ;
    o.seed = 1234;
    const int n = 37, steps = 300;  // 37: not a whole number of blocks
    std::vector<uint8_t> flags;
    const auto batched = run_batch(r, o, n, 2, steps, &flags);
    int touched = 0;
    for (int i = 0; i < n; ++i) {
      Vehicle v(r, o, static_cast<uint64_t>(i));
      v.set_scales(sample_scales(ScaleRanges{0.2, 0.2, 0.15, 0.3}, 7, static_cast<uint64_t>(i)));
      v.reset(initial(i));
      for (int k = 0; k < steps; ++k) {
        for (int j = 0; j < 4; ++j) v.set_command(j, command(i, j, k));
        v.step();
      }
      EXPECT_TRUE(same_bits(v.state(), batched[static_cast<size_t>(i)])) << "vehicle " << i;
      EXPECT_EQ(v.flags(), flags[static_cast<size_t>(i)]) << "vehicle " << i;
      touched += v.on_ground();
    }
    EXPECT_GT(touched, 0);  // some vehicles hit the ground: contact is covered too
  }
}

TEST(SimBatch, ThreadCountAndBatchSizeDoNotChangeResults) {
  const RobotConfig r = noisy_x500();
  SimOptions o;
  o.dt = 0.002;
  const auto a = run_batch(r, o, 70, 1, 100, nullptr);
  const auto b = run_batch(r, o, 70, 2, 100, nullptr);
  const auto c = run_batch(r, o, 40, 2, 100, nullptr);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_bits(a[i], b[i])) << i;
  for (size_t i = 0; i < c.size(); ++i) EXPECT_TRUE(same_bits(a[i], c[i])) << i;
}

TEST(SimBatch, KernelVariantsAgreeBitwise) {
  const RobotConfig r = noisy_x500();
  SimOptions o;
  o.dt = 0.002;
  const auto best = run_batch(r, o, 33, 1, 100, nullptr);
  for (const char* cap : {"generic", "avx2"}) {
    setenv("NNFC_SIM_KERNEL", cap, 1);
    const auto other = run_batch(r, o, 33, 1, 100, nullptr);
    unsetenv("NNFC_SIM_KERNEL");
    for (size_t i = 0; i < best.size(); ++i) EXPECT_TRUE(same_bits(best[i], other[i])) << cap << " vehicle " << i;
  }
}

TEST(SimBatch, DeterministicForASeedAndDifferentForAnother) {
  const RobotConfig r = noisy_x500();
  SimOptions o;
  o.dt = 0.002;
  o.seed = 5;
  const auto a = run_batch(r, o, 20, 2, 200, nullptr);
  const auto b = run_batch(r, o, 20, 2, 200, nullptr);
  o.seed = 6;
  const auto c = run_batch(r, o, 20, 2, 200, nullptr);
  int differ = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same_bits(a[i], b[i])) << i;
    differ += !same_bits(a[i], c[i]);
  }
  EXPECT_EQ(differ, 20);  // the disturbance streams depend on the seed
}

TEST(SimBatch, ScalesAreSeededAndWithinRanges) {
  const ScaleRanges ranges{0.2, 0.1, 0.15, 0.3};
  double lo = 10, hi = 0;
  for (uint64_t i = 0; i < 200; ++i) {
    const ParamScales s = sample_scales(ranges, 3, i);
    const ParamScales again = sample_scales(ranges, 3, i);
    EXPECT_EQ(s.mass, again.mass);
    EXPECT_EQ(s.motor_time_constant, again.motor_time_constant);
    EXPECT_GE(s.mass, 0.8);
    EXPECT_LE(s.mass, 1.2);
    EXPECT_GE(s.inertia.minCoeff(), 0.9);
    EXPECT_LE(s.inertia.maxCoeff(), 1.1);
    EXPECT_GE(s.thrust_coefficient, 0.85);
    EXPECT_LE(s.motor_time_constant, 1.3);
    lo = std::min(lo, s.mass);
    hi = std::max(hi, s.mass);
  }
  EXPECT_LT(lo, 0.85);  // the range is used, not a constant
  EXPECT_GT(hi, 1.15);
  EXPECT_NE(sample_scales(ranges, 3, 0).mass, sample_scales(ranges, 4, 0).mass);
}

TEST(SimBatch, HeavierVehicleSinksUnderNominalHoverThrust) {
  const RobotConfig r = test::ideal("x500");
  SimOptions o;
  o.dt = 0.002;
  o.ground = false;
  Batch b(r, 2, o);
  ParamScales heavy;
  heavy.mass = 1.2;
  b.set_scales(1, heavy);
  const float t = static_cast<float>(hover_thrust_per_motor(r, o.gravity));
  for (int i = 0; i < 2; ++i) {
    Batch::State s;
    s.position = {0, 0, -10};
    for (int j = 0; j < 4; ++j)
      s.rotor_speed[static_cast<size_t>(j)] = static_cast<float>(std::sqrt(t / thrust_coefficient(r.motors[0])));
    b.reset(i, s);
    for (int j = 0; j < 4; ++j) b.set_thrust(i, j, t);
  }
  for (int k = 0; k < 500; ++k) b.step();
  EXPECT_NEAR(b.state(0).position.z(), -10.0f, 1e-3f);
  // 1 s at g (1 - 1/1.2) downward: ~0.82 m
  EXPECT_NEAR(b.state(1).position.z(), -10.0 + 0.5 * o.gravity * (1 - 1 / 1.2), 0.01);
}

TEST(SimBatch, BadArgumentsAreErrors) {
  const RobotConfig r = test::ideal("x500");
  EXPECT_THROW(Batch(r, 0, SimOptions{}), std::invalid_argument);
  SimOptions o;
  o.dt = 0;
  EXPECT_THROW(Batch(r, 1, o), std::invalid_argument);
  Batch b(r, 3, SimOptions{});
  std::vector<float> wrong(5);
  EXPECT_THROW(b.set_commands(wrong), std::invalid_argument);
  ParamScales s;
  s.mass = 0;
  EXPECT_THROW(b.set_scales(0, s), std::invalid_argument);
  EXPECT_THROW(b.set_command(3, 0, 0.5f), std::out_of_range);
  EXPECT_THROW(b.set_command(0, 4, 0.5f), std::out_of_range);
  EXPECT_THROW(b.state(-1), std::out_of_range);
  Batch::State zero_q;
  zero_q.attitude.coeffs().setZero();
  EXPECT_THROW(b.reset(0, zero_q), std::invalid_argument);
  RobotConfig none = r;
  none.motors.clear();
  EXPECT_THROW(Batch(none, 1, SimOptions{}), ConfigError);
}

}  // namespace
}  // namespace nnfc::sim
