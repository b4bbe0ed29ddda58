// The observation builder against hand-computed frames and against PX4's formula
// R_ENU = F P R_NED F^T, v_ENU = F P v_NED (CONVENTIONS.md) on random attitudes.
#include <gtest/gtest.h>

#include <array>
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "modules/neural_control/observation.h"

namespace nc = nnfc::neural_control;

namespace {
constexpr float kTol = 1e-6f;

// q as the module tilts it into the force F with the gain (apply_external_force's two steps).
void tilt_attitude(float q[4], const float force_ned[3], float mass, float gain) {
  const float w = mass * 9.80665f;
  float h[3];
  nc::tilt_force(h, force_ned, w, gain);
  nc::tilt_attitude_holding(q, h);
}

struct Obs {
  float v[15];
};
Obs build(const float q[4], const float pos[3] = nullptr, const float vel[3] = nullptr, const float rates[3] = nullptr,
          const float sp[3] = nullptr) {
  const float z[3] = {0, 0, 0};
  Obs o;
  nc::build_observation(q, pos ? pos : z, vel ? vel : z, rates ? rates : z, sp ? sp : z, o.v);
  return o;
}
void expect_rot6d(const Obs& o, std::initializer_list<float> want) {
  int i = 3;
  for (float w : want) EXPECT_NEAR(o.v[i++], w, kTol) << "observation " << i - 1;
}
}  // namespace

TEST(NeuralObservation, LevelFacingNorth) {
  // Body FLU x = north = ENU (0,1,0); FLU y = left = west = ENU (-1,0,0); FLU z = up.
  // R_ENU<-FLU columns are those vectors: rows (0,-1,0), (1,0,0).
  const float q[4] = {1, 0, 0, 0};
  expect_rot6d(build(q), {0, -1, 0, 1, 0, 0});
}

TEST(NeuralObservation, LevelFacingEast) {
  // Yaw +90 deg (NED, about down): forward = east, left = north, so R_ENU<-FLU = I.
  const float s = std::sqrt(0.5f);
  const float q[4] = {s, 0, 0, s};
  expect_rot6d(build(q), {1, 0, 0, 0, 1, 0});
}

TEST(NeuralObservation, RolledRightFacingNorth) {
  // Roll +90 deg (right side down): forward = north (0,1,0), left = up (0,0,1), up = east (1,0,0).
  const float s = std::sqrt(0.5f);
  const float q[4] = {s, s, 0, 0};
  expect_rot6d(build(q), {0, 0, 1, 1, 0, 0});
}

TEST(NeuralObservation, PitchedUpFacingNorth) {
  // Pitch +90 deg (nose up): forward = up (0,0,1), left = west (-1,0,0), up = south (0,-1,0).
  const float s = std::sqrt(0.5f);
  const float q[4] = {s, 0, s, 0};
  expect_rot6d(build(q), {0, -1, 0, 0, 0, -1});
}

TEST(NeuralObservation, PositionVelocityRatesHandComputed) {
  const float q[4] = {1, 0, 0, 0};
  const float pos[3] = {1, 2, -3};            // NED
  const float sp[3] = {0, 0, -1};             // NED: error (-1, -2, 2) NED = (-2, -1, -2) ENU
  const float vel[3] = {1, 2, 3};             // NED -> ENU (2, 1, -3)
  const float rates[3] = {0.1f, 0.2f, 0.3f};  // FRD -> FLU (0.1, -0.2, -0.3)
  Obs o = build(q, pos, vel, rates, sp);
  const float want_pos[3] = {-2, -1, -2}, want_vel[3] = {2, 1, -3}, want_rates[3] = {0.1f, -0.2f, -0.3f};
  for (int i = 0; i < 3; ++i) {
    EXPECT_FLOAT_EQ(o.v[i], want_pos[i]);
    EXPECT_FLOAT_EQ(o.v[9 + i], want_vel[i]);
    EXPECT_FLOAT_EQ(o.v[12 + i], want_rates[i]);
  }
}

TEST(NeuralObservation, MatchesPx4FormulaOnRandomAttitudes) {
  Eigen::Matrix3d F = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Matrix3d P;
  P << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::Quaterniond qd(n(rng), n(rng), n(rng), n(rng));
    qd.normalize();
    const Eigen::Matrix3d R = qd.toRotationMatrix();  // FRD -> NED
    const Eigen::Matrix3d R_enu = F * P * R * F.transpose();
    Eigen::Vector3d pos(n(rng), n(rng), n(rng)), sp(n(rng), n(rng), n(rng)), vel(n(rng), n(rng), n(rng)),
        rates(n(rng), n(rng), n(rng));
    const Eigen::Vector3d err_enu = F * P * (sp - pos), vel_enu = F * P * vel, rates_flu = F * rates;

    const float q[4] = {float(qd.w()), float(qd.x()), float(qd.y()), float(qd.z())};
    const float pf[3] = {float(pos.x()), float(pos.y()), float(pos.z())};
    const float sf[3] = {float(sp.x()), float(sp.y()), float(sp.z())};
    const float vf[3] = {float(vel.x()), float(vel.y()), float(vel.z())};
    const float rf[3] = {float(rates.x()), float(rates.y()), float(rates.z())};
    Obs o = build(q, pf, vf, rf, sf);
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(o.v[i], err_enu(i), 1e-5) << "trial " << trial;
      ASSERT_NEAR(o.v[3 + i], R_enu(0, i), 1e-5) << "trial " << trial;
      ASSERT_NEAR(o.v[6 + i], R_enu(1, i), 1e-5) << "trial " << trial;
      ASSERT_NEAR(o.v[9 + i], vel_enu(i), 1e-5) << "trial " << trial;
      ASSERT_NEAR(o.v[12 + i], rates_flu(i), 1e-5) << "trial " << trial;
    }
    ASSERT_NEAR(nc::cos_tilt(q), R(2, 2), 1e-5);
  }
}

// NN_EXTF_TILT: the attitude the policy sees is relative to the tilt that holds the external force at hover
// (thrust along -body z against mass g down plus the push). Expected attitudes from Eigen's axis-angle,
// not from the code under test: nose up by atan(F / (m g)) holds a push north, right side up one east.
TEST(NeuralObservation, TiltIntoAForceSeesTheAttitudeThatHoldsItAsLevel) {
  const float m = 1.5f, g = 9.80665f;
  auto quat = [](const Eigen::Quaternionf& e) { return std::array<float, 4>{e.w(), e.x(), e.y(), e.z()}; };
  auto expect_quat = [](const float q[4], const Eigen::Quaternionf& want, const char* what) {
    const float dot = q[0] * want.w() + q[1] * want.x() + q[2] * want.y() + q[3] * want.z();
    EXPECT_NEAR(std::abs(dot), 1.f, 1e-6f) << what;
  };
  const float north[3] = {2.f, 0.f, 0.f}, east[3] = {0.f, 2.f, 0.f};
  const float th = std::atan2(2.f, m * g);
  auto q = quat(Eigen::Quaternionf(Eigen::AngleAxisf(th, Eigen::Vector3f::UnitY())));
  tilt_attitude(q.data(), north, m, 1.f);
  expect_quat(q.data(), Eigen::Quaternionf::Identity(), "nose up into a push north: level");
  q = quat(Eigen::Quaternionf(Eigen::AngleAxisf(-th, Eigen::Vector3f::UnitX())));
  tilt_attitude(q.data(), east, m, 1.f);
  expect_quat(q.data(), Eigen::Quaternionf::Identity(), "left side down into a push east: level");
  // Facing east, the same push north: the tilt is about the world's axis, the heading stays.
  const Eigen::Quaternionf yaw(Eigen::AngleAxisf(1.5707963f, Eigen::Vector3f::UnitZ()));
  q = quat(Eigen::Quaternionf(Eigen::AngleAxisf(th, Eigen::Vector3f::UnitY())) * yaw);
  tilt_attitude(q.data(), north, m, 1.f);
  expect_quat(q.data(), yaw, "facing east, tilted into the push: level, facing east");
  // Half the gain: half the push held; a level vehicle sees itself tilted the other way.
  q = {1, 0, 0, 0};
  tilt_attitude(q.data(), north, m, 0.5f);
  expect_quat(q.data(), Eigen::Quaternionf(Eigen::AngleAxisf(-std::atan2(1.f, m * g), Eigen::Vector3f::UnitY())),
              "gain 0.5");
  // A push that also lifts leaves less thrust to hold, so the same push north takes more tilt (one that
  // presses down, less).
  for (const float up : {-4.f, 3.f}) {
    const float lifted[3] = {2.f, 0.f, up};
    q = quat(Eigen::Quaternionf(Eigen::AngleAxisf(std::atan2(2.f, m * g + up), Eigen::Vector3f::UnitY())));
    tilt_attitude(q.data(), lifted, m, 1.f);
    expect_quat(q.data(), Eigen::Quaternionf::Identity(), up < 0 ? "lifted: tilted further, level" : "pressed: level");
  }
  // A wild estimate (100 N) holds at most kMaxExtfTilt of the weight per axis, and the weight x (1 +-
  // kMaxExtfLift) down.
  auto tan_seen = [&](const float force[3]) {
    std::array<float, 4> l = {1, 0, 0, 0};
    tilt_attitude(l.data(), force, m, 1.f);
    const Eigen::Vector3f d = Eigen::Quaternionf(l[0], l[1], l[2], l[3]).conjugate() * Eigen::Vector3f::UnitZ();
    return std::array<float, 2>{d.x() / d.z(), d.y() / d.z()};
  };
  const float wild_down[3] = {100.f, -100.f, 50.f}, wild_up[3] = {100.f, -100.f, -50.f};
  const float most = nc::kMaxExtfTilt / (1.f + nc::kMaxExtfLift), least = nc::kMaxExtfTilt / (1.f - nc::kMaxExtfLift);
  EXPECT_NEAR(tan_seen(wild_down)[0], most, 1e-5f);
  EXPECT_NEAR(tan_seen(wild_down)[1], -most, 1e-5f);
  EXPECT_NEAR(tan_seen(wild_up)[0], least, 1e-5f);
  EXPECT_NEAR(tan_seen(wild_up)[1], -least, 1e-5f);
}

// From the estimator's topic (module and deployed eval): only a valid, fresh estimate leans (k > 0) or tilts
// (gain > 0) anything, and only it reaches the envelope.
TEST(NeuralObservation, AnExternalForceEstimateOnlyWhenValidAndFresh) {
  const float m = 1.5f;
  nnfc::msg::external_force_estimate_s f{};
  f.timestamp = 1000000;
  f.force[0] = 2.f;
  f.valid = true;
  struct Seen {
    const float* force;
    float sp_x, q_y;
  };
  auto seen = [&](uint64_t now, float k, float gain) {
    float sp[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}, w[3] = {0, 0, 0};
    nc::TiltRate tr;
    const float* force = nc::apply_external_force(f, now, m, k, gain, 0.f, tr, sp, q, w);
    return Seen{force, sp[0], q[2]};
  };
  const uint64_t last = 1000000 + nnfc::msg::external_force_estimate_s::kStaleAfterUs;
  Seen s = seen(last, 10.f, 1.f);
  EXPECT_EQ(s.force, f.force);
  EXPECT_NEAR(s.sp_x, -2.f / (m * 10.f), 1e-6f) << "leaned against the push";
  EXPECT_LT(s.q_y, -0.01f) << "tilted";
  s = seen(last, 0.f, 0.f);
  EXPECT_EQ(s.force, f.force) << "the envelope takes it with the lean and tilt off";
  EXPECT_EQ(s.sp_x, 0.f);
  EXPECT_EQ(s.q_y, 0.f);
  s = seen(last + 1, 10.f, 1.f);
  EXPECT_EQ(s.force, nullptr) << "stale";
  EXPECT_EQ(s.sp_x, 0.f);
  EXPECT_EQ(s.q_y, 0.f);
  f.valid = false;
  s = seen(1000000, 10.f, 1.f);
  EXPECT_EQ(s.force, nullptr) << "invalid";
  EXPECT_EQ(s.sp_x, 0.f);
  EXPECT_EQ(s.q_y, 0.f);
}

// A vehicle that follows the tilt exactly as the push grows (2 N/s north, and lifting at 2 N/s: about NED
// y), kTiltTauS behind it (the tilt's low-pass: a ramp's lag), turns at the tilt's rate; what the policy
// sees is level and at rest, the rates too (relative_rates). At the mode's entry (dt 0) the turn starts
// afresh.
TEST(NeuralObservation, ATiltThatTurnsIsSeenAtRest) {
  const float m = 1.5f, w = m * 9.80665f, ramp = 2.f, dt = 1.f / 650.f;
  nnfc::msg::external_force_estimate_s f{};
  f.valid = true;
  nc::TiltRate tr;
  float seen_rate = 1.f, body_rate = 0.f, seen_tilt = 1.f;
  // About +y: body z (down) toward +x, holding (fx, 0, w + fz).
  auto tilt_at = [&](float t) { return std::atan2(ramp * t, w - ramp * t); };
  for (int k = 0; k <= 650; ++k) {
    const float t = k * dt, fx = ramp * t;
    f.timestamp = 1000000 + static_cast<uint64_t>(k) * 1538;
    f.force[0] = fx;
    f.force[2] = -ramp * t;
    const float lagged = std::max(0.f, t - nc::kTiltTauS), fl = ramp * lagged;
    const float th = tilt_at(lagged);
    float q[4] = {std::cos(0.5f * th), 0.f, std::sin(0.5f * th), 0.f};
    // d/dt atan2(a t, w - a t) = a w / ((a t)^2 + (w - a t)^2)
    body_rate = ramp * w / (fl * fl + (w - fl) * (w - fl));
    float rates[3] = {0.f, body_rate, 0.f}, sp[3] = {0, 0, 0};
    nc::apply_external_force(f, f.timestamp, m, 0.f, 1.f, k == 0 ? 0.f : dt, tr, sp, q, rates);
    seen_rate = std::sqrt(rates[0] * rates[0] + rates[1] * rates[1] + rates[2] * rates[2]);
    seen_tilt = std::acos(std::min(1.f, nc::cos_tilt(q)));
  }
  EXPECT_GT(body_rate, 0.12f);
  EXPECT_LT(seen_rate, 0.05f * body_rate) << "the policy sees the body's rate relative to the tilt's turn";
  EXPECT_LT(seen_tilt, 1e-3f);
  // Entry: dt 0 forgets the turn; the rates pass as they are.
  float q[4] = {1, 0, 0, 0}, rates[3] = {0.f, 0.1f, 0.f}, sp[3] = {0, 0, 0};
  nc::apply_external_force(f, f.timestamp, m, 0.f, 1.f, 0.f, tr, sp, q, rates);
  EXPECT_EQ(rates[1], 0.1f);
  EXPECT_EQ(tr.turn[1], 0.f);
}

// The tilt follows a push that comes on at once over kTiltTauS (63% of it by then); the lean at once.
TEST(NeuralObservation, TheTiltFollowsAStepLowPassed) {
  const float m = 1.5f, w = m * 9.80665f, dt = 1.f / 650.f;
  nnfc::msg::external_force_estimate_s f{};
  f.valid = true;
  nc::TiltRate tr;
  const int n = static_cast<int>(std::lround(nc::kTiltTauS / dt));
  for (int k = 0; k <= n; ++k) {
    f.timestamp = 1000000 + static_cast<uint64_t>(k) * 1538;
    f.force[0] = k == 0 ? 0.f : 3.f;
    float q[4] = {1, 0, 0, 0}, rates[3] = {0, 0, 0}, sp[3] = {0, 0, 0};
    nc::apply_external_force(f, f.timestamp, m, 10.f, 1.f, k == 0 ? 0.f : dt, tr, sp, q, rates);
    if (k > 0) {
      EXPECT_NEAR(sp[0], -3.f / (m * 10.f), 1e-6f) << "the lean at once, step " << k;
    }
  }
  EXPECT_NEAR(tr.h[0], 3.f * (1.f - std::exp(-1.f)), 0.03f);
  EXPECT_NEAR(tr.h[2], w, 1e-4f);
}
