// Ground contact (rest, lift-off, touchdown, crash) and the sensor / estimate models.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/motor_model.h"
#include "sim/sensors.h"
#include "sim/vehicle.h"
#include "sim_test_util.h"

namespace nnfc::sim {
namespace {

constexpr double g = kStandardGravity;

TEST(SimGround, RestingNeitherSinksNorBounces) {
  const RobotConfig r = test::ideal("x500");
  SimOptions o;
  o.dt = 0.001;
  Vehicle v(r, o);
  v.reset(Vehicle::State{});  // on the ground, motors off
  EXPECT_TRUE(v.on_ground());
  const float below_hover = static_cast<float>(0.9 * hover_thrust_per_motor(r, g));
  for (int k = 0; k < 3000; ++k) {
    if (k == 1000)
      for (int j = 0; j < 4; ++j) v.set_thrust(j, below_hover);  // spinning up but not enough to lift
    v.step();
    ASSERT_EQ(v.state().position.z(), 0.0f) << k;
    ASSERT_EQ(v.state().velocity.norm(), 0.0f) << k;
    ASSERT_TRUE(v.on_ground());
    ASSERT_FALSE(v.flags() & kTouchdown) << k;
  }
  EXPECT_FALSE(v.crashed());
  // Resting: the accelerometer reads the ground's push, -g along body z.
  EXPECT_NEAR(v.specific_force_body().z(), -g, 1e-4);
  // Enough thrust lifts it off.
  for (int j = 0; j < 4; ++j) v.set_thrust(j, static_cast<float>(1.2 * hover_thrust_per_motor(r, g)));
  for (int k = 0; k < 500; ++k) v.step();
  EXPECT_LT(v.state().position.z(), -0.05f);
  EXPECT_FALSE(v.on_ground());
}

TEST(SimGround, GentleLandingIsATouchdownAndAHardOneACrash) {
  const RobotConfig r = test::ideal("x500");  // crash_speed 3 m/s
  SimOptions o;
  o.dt = 0.001;
  for (double height : {0.2, 1.0}) {  // impact at ~2.0 m/s and ~4.4 m/s
    Vehicle v(r, o);
    Vehicle::State s;
    s.position = {0, 0, static_cast<float>(-height)};
    v.reset(s);
    int touchdowns = 0, first = -1;
    for (int k = 0; k < 1500; ++k) {
      v.step();
      if (v.flags() & kTouchdown) {
        ++touchdowns;
        if (first < 0) first = k;
      }
    }
    EXPECT_EQ(touchdowns, 1) << height;  // no bounce
    EXPECT_NEAR((first + 1) * o.dt, std::sqrt(2 * height / g), 2e-3) << height;
    EXPECT_TRUE(v.on_ground());
    EXPECT_EQ(v.state().position.z(), 0.0f);
    EXPECT_EQ(v.crashed(), height > 0.5) << height;
  }
}

TEST(SimGround, LandingTiltedIsACrash) {
  const RobotConfig r = test::ideal("x500");  // crash tilt 60 deg
  SimOptions o;
  o.dt = 0.001;
  Vehicle v(r, o);
  Vehicle::State s;
  s.position = {0, 0, -0.05f};
  s.attitude = Eigen::Quaternionf(Eigen::AngleAxisf(1.3f, Eigen::Vector3f::UnitX()));
  v.reset(s);
  for (int k = 0; k < 300; ++k) v.step();
  EXPECT_TRUE(v.crashed());
  v.reset(Vehicle::State{});
  EXPECT_FALSE(v.crashed());  // reset clears it
}

TEST(SimImu, RateNoiseAndBias) {
  ImuAxisConfig gyro{650, 0.01, 0.0, 0.0}, accel{650, 0.1, 0.05, 0.0};
  ImuModel imu(gyro, accel, 42);
  const double dt = 1.0 / 4000;
  int samples = 0;
  double sum = 0, sum_sq = 0, acc_sum = 0;
  const Eigen::Vector3d omega(0.3, -0.2, 0.1), f(0, 0, -g);
  for (int k = 0; k < 8000; ++k) {  // 2 s
    if (imu.update(k * dt, omega, f)) {
      ++samples;
      const double e = imu.sample().gyro.x() - omega.x();
      sum += e;
      sum_sq += e * e;
      acc_sum += imu.sample().accel.z() - f.z();
    }
  }
  EXPECT_NEAR(samples, 1300, 2);
  const double mean = sum / samples, sd = std::sqrt(sum_sq / samples - mean * mean);
  EXPECT_NEAR(sd, 0.01, 0.001);
  EXPECT_NEAR(mean, 0.0, 0.002);  // no gyro bias configured
  // The accelerometer's constant bias shows in its mean (noise averages out: 0.1/sqrt(1300) ~ 0.003).
  EXPECT_NEAR(acc_sum / samples, imu.accel_bias().z(), 0.01);
  EXPECT_GT(std::abs(imu.accel_bias().z()) + std::abs(imu.accel_bias().x()) + std::abs(imu.accel_bias().y()), 0.0);
}

// The accelerometer reads the mean specific force since its last sample (a real IMU's delta velocity):
// a one-physics-step impulse (a touchdown) between samples is seen in full, not only when it happens to
// fall on a sampled step. Four physics steps per sample here.
TEST(SimImu, AccelIsTheMeanSinceTheLastSample) {
  ImuAxisConfig gyro{250, 0.0, 0.0, 0.0}, accel{250, 0.0, 0.0, 0.0};
  ImuModel imu(gyro, accel, 1);
  const double dt = 1.0 / 1000;
  const Eigen::Vector3d omega(0, 0, 0), rest(0, 0, -g), impulse(0, 0, -g - 400);
  ASSERT_TRUE(imu.update(0, omega, rest));
  EXPECT_NEAR(imu.sample().accel.z(), -g, 1e-12);
  int samples = 0;
  for (int k = 1; k <= 8; ++k) {
    // The impulse in the second physics step after a sample: not on a sampled step.
    if (imu.update(k * dt, omega, k == 2 ? impulse : rest)) {
      ++samples;
      EXPECT_NEAR(imu.sample().accel.z(), k == 4 ? -g - 100 : -g, 1e-9) << "sample at step " << k;
    }
  }
  EXPECT_EQ(samples, 2);
}

TEST(SimEstimate, RateLatencyAndNoise) {
  EstimateConfig cfg{100, 10, 0.002, 0.0, 0.0};
  EstimateModel est(cfg, 1);
  const double dt = 0.0005;
  int count = 0;
  double sq = 0;
  for (int k = 0; k <= 4000; ++k) {  // 2 s, truth moving at 1 m/s along x
    const double t = k * dt;
    const Eigen::Vector3d p(t, 0, -1), v(1, 0, 0);
    if (est.update(t, p, v, Eigen::Quaterniond::Identity())) {
      ++count;
      const Estimate& e = est.latest();
      EXPECT_NEAR(e.time_available - e.time, 0.010, 1e-9);
      EXPECT_NEAR(t, e.time_available, 1e-9);  // delivered when due
      // The estimate shows where the vehicle was 10 ms ago.
      EXPECT_NEAR(e.position.x(), t - 0.010, 0.01);
      sq += (e.position.y()) * (e.position.y());
      EXPECT_EQ(e.velocity, v);  // velocity noise 0
      EXPECT_NEAR(e.attitude.w(), 1.0, 1e-12);
    }
  }
  EXPECT_NEAR(count, 199, 2);  // 100 Hz over 2 s, the first 10 ms still in flight
  EXPECT_NEAR(std::sqrt(sq / count), 0.002, 0.0004);
}

}  // namespace
}  // namespace nnfc::sim
