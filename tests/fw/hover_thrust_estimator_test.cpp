// The hover thrust estimator alone: fed the accelerometer of a vehicle that differs from the airframe's
// model (heavier, weaker motors), it must find the thrust delivered per modelled newton, glide there
// from 1, hold while not flying and stay within its range.
#include "modules/estimator/hover_thrust_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "boards/sitl/sitl_board.h"
#include "core/math.h"
#include "core/thrust_curve.h"

namespace {

using nnfc::estimator::HoverThrustEstimator;

constexpr float kDt = 1.f / 650.f;  // the gyro rate: one accelerometer sample per gyro sample

nnfc::core::Airframe quad() {
  nnfc::core::Airframe a;
  a.num_motors = 4;
  a.mass = 2.f;
  for (int i = 0; i < 4; ++i) {
    a.motors[i].axis[2] = -1.f;
    a.motors[i].max_thrust = 10.f;
  }
  return a;
}

// The accelerometer's z (FRD specific force) of a vehicle of `mass` whose motors deliver `thrust_scale`
// times the curve's thrust for these commands (THR_MDL_FAC f).
float accel_z(const float control[4], float f, float mass, float thrust_scale) {
  float t = 0.f;
  for (int i = 0; i < 4; ++i) t += 10.f * nnfc::core::command_to_thrust_fraction(control[i], f) * thrust_scale;
  return -t / mass;
}

// Feeds `seconds` of samples; the commands wobble +-10% around the ones that hold this vehicle, as a
// controller's would (instant motors: the estimator's motor lag is configured 0 here).
void fly(HoverThrustEstimator& e, float seconds, float mass, float thrust_scale, float f = 0.f, bool airborne = true) {
  const float hover = nnfc::core::thrust_fraction_to_command(mass * nnfc::core::kGravity / (40.f * thrust_scale), f);
  for (int k = 0; k < static_cast<int>(seconds / kDt); ++k) {
    const float c = hover * (1.f + 0.1f * std::sin(0.01f * k));
    const float control[4] = {c, c, c, c};
    const float acc[3] = {0.f, 0.f, accel_z(control, f, mass, thrust_scale)};
    e.update(acc, control, 4, kDt, airborne);
  }
}

TEST(HoverThrustEstimator, FindsTheThrustDeliveredPerModelledNewton) {
  struct Case {
    float mass, thrust_scale, f, want;
  };
  for (const Case c : {Case{2.4f, 1.f, 0.f, 1.f / 1.2f}, Case{2.f, 0.85f, 0.f, 0.85f}, Case{2.f, 1.f, 0.3f, 1.f},
                       Case{2.4f, 0.85f, 0.3f, 0.85f / 1.2f}, Case{1.6f, 1.f, 0.f, 1.25f}}) {
    HoverThrustEstimator e;
    e.configure(1.f, 0.4f, quad(), c.f, 0.f);
    fly(e, 6.f, c.mass, c.thrust_scale, c.f);
    EXPECT_NEAR(e.ratio(), c.want, 0.005f) << "mass " << c.mass << " thrust x" << c.thrust_scale << " f " << c.f;
    EXPECT_TRUE(e.valid());
    // The hover command holds the vehicle at the found ratio: the modelled thrust of it, times the ratio,
    // equals the airframe's weight.
    const float u = e.hover_command();
    EXPECT_NEAR(40.f * nnfc::core::command_to_thrust_fraction(u, c.f) * e.ratio(), 2.f * nnfc::core::kGravity, 0.01f);
  }
}

TEST(HoverThrustEstimator, GlidesFromOneAndIsValidAfterThreeTimeConstants) {
  HoverThrustEstimator e;
  e.configure(1.f, 0.4f, quad(), 0.f, 0.f);
  EXPECT_FLOAT_EQ(e.ratio(), 1.f);
  EXPECT_FALSE(e.valid());
  float last = 1.f;
  for (int k = 0; k < 650 * 3; ++k) {
    fly(e, kDt, 2.4f, 1.f);
    ASSERT_LE(std::fabs(e.ratio() - last), 0.001f) << "a step at sample " << k;
    ASSERT_LE(e.ratio(), last + 1e-6f) << "heavier: the ratio only falls";
    last = e.ratio();
    if (k < 650 * 3 - 10) {
      ASSERT_FALSE(e.valid()) << k;
    }
  }
  fly(e, 0.01f, 2.4f, 1.f);
  EXPECT_TRUE(e.valid());
  // One time constant in, about two thirds of the way from 1 to 1/1.2 (a ratio of two first-order
  // filters started at the model's weight: close to, not exactly, first order).
  HoverThrustEstimator g;
  g.configure(1.f, 0.4f, quad(), 0.f, 0.f);
  fly(g, 1.f, 2.4f, 1.f);
  EXPECT_NEAR((1.f - g.ratio()) / (1.f - 1.f / 1.2f), 0.65f, 0.05f);
}

TEST(HoverThrustEstimator, HoldsWhileNotFlying) {
  HoverThrustEstimator e;
  e.configure(1.f, 0.4f, quad(), 0.f, 0.f);
  fly(e, 6.f, 2.4f, 1.f);
  const float found = e.ratio();
  // On the ground with motors off (NaN), idling (below 30% of hover), or told not airborne: no change,
  // whatever the accelerometer says (the ground's push reads as 1 g of specific force).
  const float off[4] = {NAN, NAN, NAN, NAN}, idle[4] = {0.1f, 0.1f, 0.1f, 0.1f}, hover[4] = {0.5f, 0.5f, 0.5f, 0.5f};
  const float ground[3] = {0.f, 0.f, -nnfc::core::kGravity};
  for (int k = 0; k < 3000; ++k) {
    e.update(ground, off, 4, kDt, true);
    e.update(ground, idle, 4, kDt, true);
    e.update(ground, hover, 4, kDt, false);
  }
  EXPECT_FLOAT_EQ(e.ratio(), found);
  // Reconfigured (a parameter changed in flight): kept. Reset (disarmed): 1, not valid.
  e.configure(1.f, 0.4f, quad(), 0.f, 0.f);
  EXPECT_FLOAT_EQ(e.ratio(), found);
  EXPECT_TRUE(e.valid());
  e.reset();
  EXPECT_FLOAT_EQ(e.ratio(), 1.f);
  EXPECT_FALSE(e.valid());
}

TEST(HoverThrustEstimator, OffStaysAtOneAndTheRangeBoundsIt) {
  HoverThrustEstimator off;
  off.configure(0.f, 0.4f, quad(), 0.f, 0.f);
  fly(off, 3.f, 2.4f, 1.f);
  EXPECT_FLOAT_EQ(off.ratio(), 1.f);
  EXPECT_FALSE(off.valid());
  // Its motor model still runs: the external force estimate takes the thrust delivered from it.
  const float c = 0.5f, control[4] = {c, c, c, c}, acc[3] = {0.f, 0.f, -9.f};
  off.update(acc, control, 4, 0.01f, true);
  EXPECT_FLOAT_EQ(off.thrust_now(), 40.f * nnfc::core::command_to_thrust_fraction(c, 0.f));
  // Switched off after it had learnt: back to 1.
  HoverThrustEstimator e;
  e.configure(1.f, 0.4f, quad(), 0.f, 0.f);
  fly(e, 6.f, 2.4f, 1.f);
  e.configure(0.f, 0.4f, quad(), 0.f, 0.f);
  EXPECT_FLOAT_EQ(e.ratio(), 1.f);
  // A vehicle farther from the model than the range: the ratio stops at its edge.
  HoverThrustEstimator r;
  r.configure(0.5f, 0.1f, quad(), 0.f, 0.f);
  fly(r, 6.f, 2.4f, 1.f);
  EXPECT_FLOAT_EQ(r.ratio(), 0.9f);
  fly(r, 6.f, 1.6f, 1.f);
  EXPECT_FLOAT_EQ(r.ratio(), 1.1f);
}

TEST(HoverThrustEstimator, LearnsNearHoverOnly) {
  HoverThrustEstimator e;
  e.configure(1.f, 0.4f, quad(), 0.f, 0.f);
  // Climbing out at 1.5 g or sinking at 0.5 g (a corner, a braking manoeuvre; a broken accelerometer
  // reading 0): whatever the commands, the estimate holds.
  const float c[4] = {0.5f, 0.5f, 0.5f, 0.5f};
  for (const float g : {1.5f, 0.5f, 0.f})
    for (int k = 0; k < 3000; ++k) {
      const float acc[3] = {0.f, 0.f, -g * nnfc::core::kGravity};
      e.update(acc, c, 4, kDt, true);
    }
  EXPECT_FLOAT_EQ(e.ratio(), 1.f);
  EXPECT_FALSE(e.valid());
}

TEST(HoverThrustEstimator, ModelsTheMotorsLag) {
  // Commands stepping +-8% around hover every 0.25 s; the motors deliver them through a 30 ms lag. With
  // that lag modelled the ratio stays at 1; without it each step reads as a thrust error.
  auto worst = [](float modelled_tau) {
    HoverThrustEstimator e;
    e.configure(1.f, 0.4f, quad(), 0.f, modelled_tau);
    const float hover = 2.f * nnfc::core::kGravity / 40.f;
    float delivered = 0.92f * hover, dev = 0.f;  // the motors at the first command already
    for (int k = 0; k < 650 * 6; ++k) {
      const float c = hover * ((k / 162) % 2 ? 1.08f : 0.92f);
      delivered += kDt / (0.03f + kDt) * (c - delivered);
      const float control[4] = {c, c, c, c};
      const float acc[3] = {0.f, 0.f, -40.f * delivered / 2.f};
      e.update(acc, control, 4, kDt, true);
      dev = std::fmax(dev, std::fabs(e.ratio() - 1.f));
    }
    return dev;
  };
  EXPECT_LT(worst(0.03f), 0.0005f);
  EXPECT_GT(worst(0.f), 0.002f);
}

}  // namespace

// The estimator module: it learns from the accelerometer and actuator_motors only while the
// commander says the vehicle flies (armed, not landed), publishes hover_thrust_estimate at 50 Hz, and
// starts again at 1 when disarmed.
namespace {

struct EstimatorBoard : nnfc::boards::BareBoard {
  nnfc::estimator::Estimator estimator{ctx};
  uint64_t t_us = 0;
  EstimatorBoard() : BareBoard(quad()) { EXPECT_TRUE(estimator.init()); }
  // `seconds` of 650 Hz samples: hover commands, the accelerometer of a vehicle 20% heavier (or of
  // one standing on the ground), the commander's status.
  void run(float seconds, bool armed, bool landed, bool on_ground) {
    namespace msg = nnfc::msg;
    for (int k = 0; k < static_cast<int>(seconds * 650); ++k) {
      t_us += 1538;
      clock.set_us(t_us);
      msg::vehicle_status_s st{};
      st.timestamp = t_us;
      st.arming_state = armed ? msg::vehicle_status_s::kArmingStateArmed : msg::vehicle_status_s::kArmingStateDisarmed;
      st.landed = landed;
      topics.vehicle_status.publish(st);
      msg::actuator_motors_s m{};
      m.timestamp = t_us;
      for (float& c : m.control) c = NAN;
      for (int i = 0; i < 4; ++i) m.control[i] = 0.5f;
      topics.actuator_motors.publish(m);
      msg::sensor_accel_s a{};
      a.timestamp = a.timestamp_sample = t_us;
      a.z = on_ground ? -nnfc::core::kGravity : -20.f / 2.4f;  // 4 x 10 N x 0.5 on 2.4 kg
      topics.sensor_accel.publish(a);
      msg::sensor_gyro_s g{};
      g.timestamp = g.timestamp_sample = t_us;
      topics.sensor_gyro.publish(g);
      queue.run_pending();
    }
  }
  const nnfc::msg::hover_thrust_estimate_s& estimate() const { return topics.hover_thrust_estimate.latest(); }
};

TEST(EstimatorModule, HoverThrustEstimateLearnsOnlyInFlight) {
  EstimatorBoard b;
  // Armed on the ground, the detector saying landed: the ground's push is not thrust.
  b.run(4.f, true, true, true);
  EXPECT_FLOAT_EQ(b.estimate().thrust_ratio, 1.f);
  EXPECT_FALSE(b.estimate().valid);
  // 50 Hz: 200 publishes in 4 s (the first sample has no dt and publishes with the second).
  EXPECT_NEAR(static_cast<double>(b.topics.hover_thrust_estimate.generation()), 200, 2);
  // Flying: 1 / 1.2 of the model's thrust per newton.
  b.run(6.f, true, false, false);
  EXPECT_NEAR(b.estimate().thrust_ratio, 1 / 1.2, 0.003);
  EXPECT_TRUE(b.estimate().valid);
  // A parameter change in flight keeps it; landed again it holds; disarmed: back to 1.
  ASSERT_EQ(b.params.set("IMU_GYRO_CUTOFF", 50.f), nnfc::core::ParamResult::Ok);
  b.run(2.f, true, true, true);
  EXPECT_NEAR(b.estimate().thrust_ratio, 1 / 1.2, 0.003);
  b.run(0.1f, false, true, true);
  EXPECT_FLOAT_EQ(b.estimate().thrust_ratio, 1.f);
  EXPECT_FALSE(b.estimate().valid);
}

}  // namespace
