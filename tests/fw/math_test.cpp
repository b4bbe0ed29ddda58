#include <gtest/gtest.h>

#include <random>

#include "core/math.h"

namespace nnfc {
namespace {
using core::Quat;
using core::Vec3;

Quat random_quat(std::mt19937& rng) {
  std::normal_distribution<float> n(0.f, 1.f);
  return Quat{n(rng), n(rng), n(rng), n(rng)}.normalized();
}

TEST(Math, QuaternionRotationMatchesMatrixAndComposition) {
  std::mt19937 rng(3);
  for (int k = 0; k < 200; ++k) {
    Quat a = random_quat(rng), b = random_quat(rng);
    Vec3 v{0.3f, -1.2f, 2.f};
    Vec3 r1 = a.rotate(v), r2 = a.to_dcm() * v;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r1[i], r2[i], 1e-5f);
    Vec3 c1 = (a * b).rotate(v), c2 = a.rotate(b.rotate(v));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c1[i], c2[i], 1e-5f);
    Quat back = Quat::from_dcm(a.to_dcm());
    Quat ac = a.canonical();
    EXPECT_NEAR(back.w, ac.w, 1e-5f);
    EXPECT_NEAR(back.x, ac.x, 1e-5f);
    EXPECT_NEAR(back.z, ac.z, 1e-5f);
    Vec3 rv = a.to_rotation_vector();
    Quat q2 = Quat::from_rotation_vector(rv);
    EXPECT_NEAR(std::fabs(q2.w * a.w + q2.x * a.x + q2.y * a.y + q2.z * a.z), 1.f, 1e-5f);
  }
}

TEST(Math, EulerAnglesFrdNed) {
  // Yaw 90 deg: body x (forward) points east (+y NED).
  Quat q = Quat::from_euler(0, 0, core::kPi / 2);
  Vec3 f = q.rotate(Vec3{1, 0, 0});
  EXPECT_NEAR(f.y, 1.f, 1e-6f);
  // Roll +30 deg: right wing down, body y gets a +z (down) component.
  Quat r = Quat::from_euler(0.5236f, 0, 0);
  EXPECT_GT(r.rotate(Vec3{0, 1, 0}).z, 0.49f);
  Quat e = Quat::from_euler(0.1f, -0.2f, 2.5f);
  EXPECT_NEAR(e.roll(), 0.1f, 1e-5f);
  EXPECT_NEAR(e.pitch(), -0.2f, 1e-5f);
  EXPECT_NEAR(e.yaw(), 2.5f, 1e-5f);
}

TEST(Math, TwoVectorRotation) {
  std::mt19937 rng(5);
  for (int k = 0; k < 100; ++k) {
    Vec3 a = random_quat(rng).rotate(Vec3{0, 0, 1}), b = random_quat(rng).rotate(Vec3{1, 0, 0});
    Vec3 r = Quat::from_two_vectors(a, b).rotate(a);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], b[i], 1e-4f);
  }
  Vec3 z{0, 0, 1};
  Vec3 r = Quat::from_two_vectors(z, -z).rotate(z);
  EXPECT_NEAR(r.z, -1.f, 1e-5f);
}

}  // namespace
}  // namespace nnfc
