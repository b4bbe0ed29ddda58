// The external force estimator alone: fed the accelerometer of a vehicle pushed by a known force at a
// tilted, turned attitude, it must find that force in world NED, glide to it with its time constant,
// drop it when not flying and skip samples that are not numbers.
#include "modules/estimator/external_force_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using nnfc::core::Quat;
using nnfc::core::Vec3;
using nnfc::estimator::ExternalForceEstimator;

constexpr float kDt = 1.f / 650.f;
constexpr float kMass = 1.5f, kTau = 0.03f;

// 20 deg of roll after a 120 deg heading: every axis of the body differs from the world's.
Quat attitude() {
  const float h = 0.5f * 120.f * 3.14159265f / 180.f, r = 0.5f * 20.f * 3.14159265f / 180.f;
  const Quat yaw{std::cos(h), 0.f, 0.f, std::sin(h)}, roll{std::cos(r), std::sin(r), 0.f, 0.f};
  return yaw * roll;
}

// What the accelerometer reads (body FRD specific force) with thrust T along -z body and force F (world NED).
void specific_force(const Quat& q, float thrust_n, const Vec3& force, float out[3]) {
  const Vec3 f = (q.rotate(Vec3{0.f, 0.f, -thrust_n}) + force) * (1.f / kMass);
  q.rotate_inverse(f).to(out);
}

void feed(ExternalForceEstimator& e, float seconds, const Vec3& force, bool flying = true, float thrust = 16.f) {
  const Quat q = attitude();
  float acc[3];
  specific_force(q, thrust, force, acc);
  for (int k = 0; k < static_cast<int>(seconds / kDt); ++k) e.update(acc, q, thrust, kDt, flying);
}

TEST(ExternalForceEstimator, FindsThePushInWorldAxes) {
  ExternalForceEstimator e;
  e.configure(kTau, kMass);
  const Vec3 push{1.2f, -0.7f, 0.4f};
  feed(e, 0.5f, push);
  EXPECT_NEAR(e.force().x, push.x, 1e-3);
  EXPECT_NEAR(e.force().y, push.y, 1e-3);
  EXPECT_NEAR(e.force().z, push.z, 1e-3);
  EXPECT_TRUE(e.valid());
}

TEST(ExternalForceEstimator, GlidesWithItsTimeConstantAndIsValidAfterThree) {
  ExternalForceEstimator e;
  e.configure(kTau, kMass);
  feed(e, kTau, Vec3{2.f, 0.f, 0.f});
  EXPECT_NEAR(e.force().x, 2.f * (1.f - std::exp(-1.f)), 0.05) << "63% after one time constant";
  EXPECT_FALSE(e.valid());
  feed(e, 2.f * kTau + 2.f * kDt, Vec3{2.f, 0.f, 0.f});
  EXPECT_TRUE(e.valid());
}

TEST(ExternalForceEstimator, ZeroWhenNotFlyingOffOrFedNaN) {
  ExternalForceEstimator e;
  e.configure(kTau, kMass);
  feed(e, 0.5f, Vec3{1.f, 1.f, 0.f});
  feed(e, kDt, Vec3{1.f, 1.f, 0.f}, false);  // on the ground: the legs' push is no wind
  EXPECT_EQ(e.force().norm_squared(), 0.f);
  EXPECT_FALSE(e.valid());
  feed(e, 0.5f, Vec3{1.f, 1.f, 0.f}, true, 0.f);  // motors off (no modelled thrust)
  EXPECT_EQ(e.force().norm_squared(), 0.f);
  feed(e, 0.5f, Vec3{1.f, 0.f, 0.f});
  const float nan_acc[3] = {NAN, 0.f, 0.f};
  e.update(nan_acc, attitude(), 16.f, kDt, true);
  EXPECT_NEAR(e.force().x, 1.f, 1e-3) << "a NaN sample is skipped";
  e.configure(0.f, kMass);
  EXPECT_FALSE(e.enabled());
  feed(e, 0.5f, Vec3{1.f, 0.f, 0.f});
  EXPECT_EQ(e.force().norm_squared(), 0.f);
  EXPECT_FALSE(e.valid());
}

}  // namespace
