// The envelope's checks one by one (firmware/modules/neural_control/envelope.h), on the class alone:
// each limit is approached from inside and crossed, with the expected figures worked out here from the
// documented model (not from the code under test).
#include <gtest/gtest.h>

#include <cmath>

#include "core/airframe.h"
#include "core/math.h"
#include "core/params.h"
#include "modules/neural_control/envelope.h"
#include "modules/neural_control/neural_control_params.h"

namespace nc = nnfc::neural_control;
namespace core = nnfc::core;

namespace {

constexpr float kG = core::kGravity;
constexpr float kDt = 1.f / 650.f;

struct Rig {
  core::Params params;
  core::Airframe airframe;
  nc::Envelope env;
  float q[4] = {1, 0, 0, 0};
  float pos[3] = {0, 0, -1};  // 1 m above the takeoff point (home z = 0)
  float vel[3] = {0, 0, 0};
  float rates[3] = {0, 0, 0};
  float sp[3] = {0, 0, -1};

  explicit Rig(float mass = 1.656f, float max_thrust_per_motor = 20.f) {
    EXPECT_EQ(params.add(nc::kParams), core::ParamResult::Ok);
    airframe.num_motors = 4;
    const float arms[4][2] = {{0.174f, 0.174f}, {-0.174f, -0.174f}, {0.174f, -0.174f}, {-0.174f, 0.174f}};  // x500
    for (int i = 0; i < 4; ++i) {
      airframe.motors[i].max_thrust = max_thrust_per_motor;
      airframe.motors[i].position[0] = arms[i][0];
      airframe.motors[i].position[1] = arms[i][1];
    }
    airframe.mass = mass;
    airframe.inertia[0] = airframe.inertia[1] = 0.0139f;
    airframe.inertia[2] = 0.0246f;
    configure();
  }
  void configure(float home_z = 0.f) {
    env.configure(params, airframe);
    env.reset(home_z);
  }
  void set(const char* name, float v) {
    ASSERT_EQ(params.set(name, v), core::ParamResult::Ok) << name;
    env.configure(params, airframe);
  }
  float hover() const { return airframe.mass * kG; }
  // State checks over `seconds` of steady state (the rate filter settles in a few kRateFilterTau).
  nc::Fault state(float seconds = 0.2f) {
    nc::Fault f = nc::Fault::kNone;
    for (float t = 0; t < seconds && f == nc::Fault::kNone; t += kDt) f = env.check_state(q, vel, rates, kDt);
    return f;
  }
  // The same thrust on every motor (no torque), or per motor.
  nc::Fault command(float total) {
    const float t[4] = {total / 4, total / 4, total / 4, total / 4};
    return env.check_command(pos, vel, sp, t, kDt);
  }
  nc::Fault command(const float t[4]) { return env.check_command(pos, vel, sp, t, kDt); }
  // Holds `thrust` long enough for the thrust filter to settle (as a steady command would), checking.
  nc::Fault settle(float thrust, float seconds = 0.25f) {
    nc::Fault f = nc::Fault::kNone;
    for (float t = 0; t < seconds && f == nc::Fault::kNone; t += kDt) f = command(thrust);
    return f;
  }
};

float deg(float d) { return d * core::kPi / 180.f; }

}  // namespace

TEST(Envelope, HoverAtTheSetpointIsInside) {
  Rig r;
  EXPECT_EQ(r.state(), nc::Fault::kNone);
  EXPECT_EQ(r.settle(r.hover(), 2.f), nc::Fault::kNone);
  EXPECT_NEAR(r.env.figures().thrust_ratio, 1.f, 1e-3f);
  EXPECT_NEAR(std::sqrt(r.env.figures().stop_error_sq), 0.f, 1e-3f);
  EXPECT_NEAR(r.env.figures().stop_height, 1.f, 1e-3f);
}

TEST(Envelope, RollPitchRate) {
  Rig r;
  r.set("NN_MAX_RATE", 300.f);
  r.set("NN_ANG_BRAKE", 100000.f);               // level: the predicted tilt is 5-6 deg
  r.rates[0] = deg(200), r.rates[1] = deg(220);  // |.| = 297 deg/s
  EXPECT_EQ(r.state(), nc::Fault::kNone);
  r.rates[1] = deg(230);  // 305 deg/s: neither axis alone is over
  EXPECT_EQ(r.state(), nc::Fault::kRateLimit);
  r.configure();
  r.rates[0] = r.rates[1] = 0;
  r.rates[2] = deg(190);  // yaw is judged on its own limit
  EXPECT_EQ(r.state(), nc::Fault::kNone);
}

// A sustained rotation counts after the filter's lag; a limit cycle at the control rate does not.
TEST(Envelope, RateFilterSeparatesRotationFromChatter) {
  Rig r;
  r.set("NN_MAX_RATE", 300.f);
  r.set("NN_MAX_TILT", 180.f);
  for (int i = 0; i < 650; ++i) {  // 1 s of +-600 deg/s alternating every step
    r.rates[0] = deg(i % 2 ? 600.f : -600.f);
    ASSERT_EQ(r.env.check_state(r.q, r.vel, r.rates, kDt), nc::Fault::kNone) << i;
  }
  r.configure();
  r.rates[0] = deg(400);  // the filtered rate reaches 300 after tau ln(4) = 28 ms
  int steps = 0;
  nc::Fault f = nc::Fault::kNone;
  while (f == nc::Fault::kNone && steps < 650) f = r.env.check_state(r.q, r.vel, r.rates, kDt), ++steps;
  EXPECT_EQ(f, nc::Fault::kRateLimit);
  EXPECT_NEAR(steps * kDt, nc::kRateFilterTau * std::log(4.f), 3 * kDt);
}

TEST(Envelope, YawRate) {
  Rig r;
  r.set("NN_MAX_YAW_RATE", 200.f);
  r.rates[2] = deg(-195);
  EXPECT_EQ(r.state(), nc::Fault::kNone);
  r.rates[2] = deg(-205);
  EXPECT_EQ(r.state(), nc::Fault::kYawRateLimit);
}

TEST(Envelope, Speed) {
  Rig r;
  r.set("NN_MAX_SPEED", 4.f);
  r.vel[0] = 2.f, r.vel[1] = 2.f, r.vel[2] = -3.f;  // 4.12 m/s, no axis over 4
  EXPECT_EQ(r.state(), nc::Fault::kSpeedLimit);
  r.vel[2] = -2.f;  // 3.46 m/s
  EXPECT_EQ(r.state(), nc::Fault::kNone);
}

TEST(Envelope, Tilt) {
  Rig r;
  r.set("NN_MAX_TILT", 45.f);
  r.q[0] = std::cos(deg(44) / 2), r.q[2] = std::sin(deg(44) / 2);
  EXPECT_EQ(r.state(), nc::Fault::kNone);
  r.q[0] = std::cos(deg(46) / 2), r.q[2] = std::sin(deg(46) / 2);
  EXPECT_EQ(r.state(), nc::Fault::kTiltLimit);
}

// Rotating: the tilt where the cascade stops the rotation, theta + w t_a + w^2 / (2 alpha), is judged.
TEST(Envelope, PredictedTilt) {
  Rig r;
  r.set("NN_MAX_TILT", 50.f);
  r.set("NN_ATT_REACT_T", 0.04f);
  r.set("NN_ANG_BRAKE", 6000.f);
  r.set("NN_MAX_RATE", 2000.f);
  const float t = 0.04f, alpha = 6000.f;
  r.q[0] = std::cos(deg(30) / 2), r.q[1] = std::sin(deg(30) / 2);  // rolled 30 deg right
  // w t + w^2 / (2 alpha) = 20 deg
  const float w_edge = (-t + std::sqrt(t * t + 2.f * 20.f / alpha)) * alpha;  // deg/s
  r.rates[0] = deg(0.97f * w_edge);                                           // rolling further right
  EXPECT_EQ(r.state(), nc::Fault::kNone);
  const float pred = 30.f + 0.97f * w_edge * t + std::pow(0.97f * w_edge, 2.f) / (2 * alpha);
  EXPECT_NEAR(std::acos(r.env.figures().cos_tilt_pred) / deg(1), pred, 0.2f);
  r.configure();
  r.rates[0] = deg(1.03f * w_edge);
  EXPECT_EQ(r.state(), nc::Fault::kTiltLimit);
  r.configure();
  r.rates[0] = deg(-1.03f * w_edge);  // rolling back towards level
  EXPECT_EQ(r.state(), nc::Fault::kNone);
  r.configure();
  r.rates[0] = 0, r.rates[1] = deg(1.03f * w_edge);  // pitching: the tilt grows slower than the rate
  EXPECT_EQ(r.state(), nc::Fault::kNone);
}

// The policy's commanded torque: one that keeps accelerating the roll makes the same state a fault, one
// that already brakes it (a trained policy ending a turn) does not. Torque from the x500's arms: the left
// motors (2, 3) 1 N more and the right (1, 4) 1 N less: 4 x 0.174 N m about +x, 50 rad/s^2.
TEST(Envelope, PredictedTiltUsesTheCommandedTorque) {
  const float t = 0.04f, alpha = 6000.f;
  const float w_edge = (-t + std::sqrt(t * t + 2.f * 20.f / alpha)) * alpha;  // 20 deg more, no torque
  const float h = 1.656f * kG / 4.f;
  const float rolling_right[4] = {h - 1, h + 1, h + 1, h - 1}, braking[4] = {h + 1, h - 1, h - 1, h + 1};
  auto run = [&](float w, const float* cmd) {
    Rig r;
    r.set("NN_MAX_TILT", 50.f);
    r.set("NN_MAX_RATE", 2000.f);
    r.set("NN_MAX_POS_ERR", 100.f);
    r.q[0] = std::cos(deg(30) / 2), r.q[1] = std::sin(deg(30) / 2);
    r.rates[0] = deg(w);
    nc::Fault f = nc::Fault::kNone;
    for (int i = 0; i < 200 && f == nc::Fault::kNone; ++i) {  // the torque filter settles
      f = r.env.check_state(r.q, r.vel, r.rates, kDt);
      if (f == nc::Fault::kNone) r.command(cmd);
    }
    return f;
  };
  const float none[4] = {h, h, h, h};
  EXPECT_EQ(run(0.9f * w_edge, none), nc::Fault::kNone);
  EXPECT_EQ(run(0.9f * w_edge, rolling_right), nc::Fault::kTiltLimit);
  EXPECT_EQ(run(1.1f * w_edge, none), nc::Fault::kTiltLimit);
  EXPECT_EQ(run(1.1f * w_edge, braking), nc::Fault::kNone);
}

// Descending at hover thrust from 1 m: the stop point is z + v t_r + v^2 / (2 b) below; the floor is
// NN_MIN_HGT. The speed where the stop point meets the floor is solved here.
TEST(Envelope, DescentAgainstTheFloor) {
  Rig r;
  r.set("NN_MIN_HGT", 0.5f);
  r.set("NN_REACT_T", 0.15f);
  r.set("NN_BRAKE_ACC", 5.f);
  r.set("NN_MAX_POS_ERR", 100.f);  // only the floor here
  const float t = 0.15f, b = 5.f, room = 1.f - 0.5f;
  // v t + v^2 / (2 b) = room
  const float v_edge = (-t + std::sqrt(t * t + 2.f * room / b)) * b;
  ASSERT_GT(v_edge, 0.5f);
  r.vel[2] = 0.97f * v_edge;
  EXPECT_EQ(r.settle(r.hover()), nc::Fault::kNone);
  EXPECT_NEAR(r.env.figures().stop_height, room + 0.5f - (r.vel[2] * t + r.vel[2] * r.vel[2] / (2 * b)), 2e-3f);
  r.vel[2] = 1.03f * v_edge;
  EXPECT_EQ(r.command(r.hover()), nc::Fault::kPredictedGround);
}

// Zero thrust while level and still: during the reaction time the vehicle falls g t^2 / 2 and reaches
// g t, which it then needs (g t)^2 / (2 b) to stop.
TEST(Envelope, ZeroThrustIsSeenBeforeTheVehicleMoves) {
  Rig r;
  r.set("NN_MAX_POS_ERR", 100.f);
  r.set("NN_THR_TIME", 10.f);  // not the thrust band here
  const float t = 0.15f, b = 5.f;
  const float drop = 0.5f * kG * t * t + (kG * t) * (kG * t) / (2 * b);  // 0.33 m
  // 5 cm above the floor (0.5 m) plus that drop the vehicle has the room, 5 cm below it does not.
  r.pos[2] = -(0.5f + drop + 0.05f);
  EXPECT_EQ(r.settle(0.f), nc::Fault::kNone);
  r.pos[2] = -(0.5f + drop - 0.05f);
  EXPECT_EQ(r.command(0.f), nc::Fault::kPredictedGround);
}

TEST(Envelope, NoTakeoffPointNoFloor) {
  Rig r;
  r.configure(NAN);
  r.set("NN_MAX_POS_ERR", 100.f);
  r.pos[2] = 0.f, r.vel[2] = 2.f;  // at the takeoff height, descending fast
  EXPECT_EQ(r.settle(r.hover()), nc::Fault::kNone);
  EXPECT_TRUE(std::isnan(r.env.figures().stop_height));
}

// Braking a descent is capped by the airframe: half of (T_max / m - g). A vehicle with a thrust-to-weight
// of 1.4 gets 0.2 g of braking, not NN_BRAKE_ACC.
TEST(Envelope, WeakAirframeBrakesLess) {
  const float mass = 1.656f, tw = 1.4f;
  Rig strong(mass), weak(mass, tw * mass * kG / 4.f);
  for (Rig* r : {&strong, &weak}) {
    r->set("NN_MAX_POS_ERR", 100.f);
    r->vel[2] = 1.2f;
  }
  const float t = 0.15f, v = 1.2f, b_weak = 0.5f * (tw - 1.f) * kG;
  const float h_weak = 1.f - (v * t + v * v / (2 * b_weak));
  ASSERT_LT(h_weak, 0.5f);
  EXPECT_EQ(strong.settle(strong.hover()), nc::Fault::kNone);
  EXPECT_EQ(weak.settle(weak.hover()), nc::Fault::kPredictedGround);
}

// Moving away from the setpoint: the predicted stop point, not the position, is judged.
TEST(Envelope, PredictedStopAgainstTheSetpoint) {
  Rig r;
  r.set("NN_MAX_POS_ERR", 1.8f);
  const float t = 0.15f, b = 5.f;
  r.pos[0] = 1.0f;  // 1 m north of the setpoint
  // Moving north at v: stop 1 + v t + v^2 / (2 b) from the setpoint.
  const float v_edge = (-t + std::sqrt(t * t + 2.f * 0.8f / b)) * b;
  r.vel[0] = 0.97f * v_edge;
  EXPECT_EQ(r.settle(r.hover()), nc::Fault::kNone);
  r.vel[0] = 1.03f * v_edge;
  EXPECT_EQ(r.command(r.hover()), nc::Fault::kPositionErrorLimit);
  // The same speed towards the setpoint is fine.
  r.vel[0] = -1.03f * v_edge;
  EXPECT_EQ(r.command(r.hover()), nc::Fault::kNone);
}

// A setpoint farther than NN_MAX_POS_ERR (an eval start 3 m out, an offboard step) is no fault while the
// vehicle closes in; the bound follows the closest approach plus 0.5 m (Envelope::kFarSetpointSlack), so
// turning away trips, and once near the bound is NN_MAX_POS_ERR again. At rest and at hover thrust the
// predicted stop is the position itself (no acceleration, no speed).
TEST(Envelope, FarSetpointBoundFollowsTheClosestApproach) {
  Rig r;  // NN_MAX_POS_ERR default 2.5 m
  r.pos[0] = 3.2f;
  EXPECT_EQ(r.command(r.hover()), nc::Fault::kNone) << "3.2 m out on entry";
  r.pos[0] = 3.6f;
  EXPECT_EQ(r.command(r.hover()), nc::Fault::kNone) << "0.4 m past the closest approach";
  r.pos[0] = 3.8f;
  EXPECT_EQ(r.command(r.hover()), nc::Fault::kPositionErrorLimit) << "0.6 m past it";

  Rig s;
  s.pos[0] = 3.2f;
  for (float x = 3.2f; x > 2.4f; x -= 0.01f) {  // closing in to 2.4 m: the bound comes down with it
    s.pos[0] = x;
    ASSERT_EQ(s.command(s.hover()), nc::Fault::kNone) << x;
  }
  s.pos[0] = 2.85f;
  EXPECT_EQ(s.command(s.hover()), nc::Fault::kNone) << "within NN_MAX_POS_ERR + slack of the best (2.4 m)";
  s.pos[0] = 2.95f;
  EXPECT_EQ(s.command(s.hover()), nc::Fault::kPositionErrorLimit);
  // Once within NN_MAX_POS_ERR - slack (2 m), the bound is NN_MAX_POS_ERR itself.
  Rig n;
  n.pos[0] = 1.9f;
  EXPECT_EQ(n.command(n.hover()), nc::Fault::kNone);
  n.pos[0] = 2.55f;
  EXPECT_EQ(n.command(n.hover()), nc::Fault::kPositionErrorLimit);
}

// Only a jump of the setpoint (>= 0.5 m in one step) re-anchors the bound; a setpoint that creeps away
// (a trajectory) is held to NN_MAX_POS_ERR.
TEST(Envelope, OnlyASetpointJumpReanchorsTheFarBound) {
  Rig r;
  EXPECT_EQ(r.command(r.hover()), nc::Fault::kNone);
  r.sp[0] = 3.f;  // a 3 m step
  EXPECT_EQ(r.command(r.hover()), nc::Fault::kNone);
  Rig c;
  nc::Fault f = nc::Fault::kNone;
  float sp = 0;
  for (; sp < 3.f && f == nc::Fault::kNone; sp += 0.01f) {
    c.sp[0] = sp;
    f = c.command(c.hover());
  }
  EXPECT_EQ(f, nc::Fault::kPositionErrorLimit);
  EXPECT_NEAR(sp, 2.5f, 0.02f) << "tripped at NN_MAX_POS_ERR";
  // The predicted stop still counts from a far start: 3.2 m out flying away at 3 m/s is beyond the bound.
  Rig m;
  m.pos[0] = 3.2f;
  m.vel[0] = 3.f;
  EXPECT_EQ(m.command(m.hover()), nc::Fault::kPositionErrorLimit);
}

// The far bound is capped at 2 NN_MAX_POS_ERR (a setpoint typed 100 m off faults at once), and a target
// that keeps jumping ahead of a vehicle that does not follow re-anchors it only while the vehicle was
// tracking: at rest at the origin, a setpoint stepping 0.6 m per control step faults at 3.6 m (anchored
// at 3.0 m, the last step the vehicle was within 2.5 m of its predicted stop; 3.0 + 0.5 < 3.6).
TEST(Envelope, FarSetpointBoundIsCappedAndNeedsTracking) {
  Rig r;
  r.sp[0] = 100.f;
  EXPECT_EQ(r.command(r.hover()), nc::Fault::kPositionErrorLimit);
  Rig c;
  c.sp[0] = 4.9f;  // just under the 5 m cap
  EXPECT_EQ(c.command(c.hover()), nc::Fault::kNone);
  Rig j;
  j.sp[0] = j.pos[0];
  nc::Fault f = j.command(j.hover());
  float sp = 0;
  while (f == nc::Fault::kNone && sp < 6.f) {
    sp += 0.6f;
    j.sp[0] = sp;
    f = j.command(j.hover());
  }
  EXPECT_EQ(f, nc::Fault::kPositionErrorLimit);
  EXPECT_NEAR(sp, 3.6f, 0.01f);
}

// Tilted at hover thrust, the thrust's horizontal part accelerates the vehicle during the reaction time:
// a = g sin(tilt) sideways, g (1 - cos(tilt)) down; displacement a t^2 / 2 + (a t)^2 / (2 b) each way.
// Sideways the cascade first levels from the tilt (not rotating: the predicted tilt is the tilt now) at
// w_l, for t_l = tilt / w_l, gaining (g / w_l) (-ln cos(tilt)) of speed: (v1 + dv / 2) t_l more, and
// the braking starts from v1 + dv.
TEST(Envelope, TiltedThrustMovesThePredictedStop) {
  const float t = 0.15f, b = 5.f, w_l = deg(150);
  auto predicted = [&](float tilt) {
    const float ah = kG * std::sin(tilt), av = kG * (1.f - std::cos(tilt));
    const float t_l = tilt / w_l, dv = kG / w_l * -std::log(std::cos(tilt)), v1 = ah * t;
    const float dh = 0.5f * ah * t * t + (v1 + 0.5f * dv) * t_l + (v1 + dv) * (v1 + dv) / (2 * b);
    const float dz = 0.5f * av * t * t + (av * t) * (av * t) / (2 * b);
    return std::sqrt(dh * dh + dz * dz);
  };
  const float limit = 0.1f;
  ASSERT_LT(predicted(deg(10)), limit);
  ASSERT_GT(predicted(deg(40)), limit);
  for (float tilt_deg : {10.f, 40.f}) {
    Rig r;
    r.set("NN_MAX_POS_ERR", limit);
    const float tilt = deg(tilt_deg);
    r.q[0] = std::cos(tilt / 2), r.q[1] = std::sin(tilt / 2);                  // roll right: thrust pushes east
    ASSERT_EQ(r.env.check_state(r.q, r.vel, r.rates, kDt), nc::Fault::kNone);  // the attitude, no rotation
    const nc::Fault f = r.command(r.hover());
    EXPECT_NEAR(std::sqrt(r.env.figures().stop_error_sq), predicted(tilt), 2e-3f) << tilt_deg;
    EXPECT_EQ(f, tilt_deg < 20 ? nc::Fault::kNone : nc::Fault::kPositionErrorLimit) << tilt_deg;
  }
}

// Tilted into a push that the tilt holds (thrust east of m g tan(tilt), the push as much west): the vehicle
// stays, and with the estimate given the prediction no longer takes it for one accelerating east. A level
// vehicle under the same push is predicted to drift with it; a wild estimate counts as at most g / 2.
TEST(Envelope, AnExternalForceMovesThePredictedStop) {
  const float tilt = deg(25), limit = 0.1f;
  auto stop_error = [&](float tilt_rad, const float* force) {
    Rig r;
    r.set("NN_MAX_POS_ERR", limit);
    r.q[0] = std::cos(tilt_rad / 2), r.q[1] = std::sin(tilt_rad / 2);
    EXPECT_EQ(r.env.check_state(r.q, r.vel, r.rates, kDt), nc::Fault::kNone);
    r.env.set_external_force(force);
    const nc::Fault f = r.settle(r.hover() / std::cos(tilt_rad));
    return std::pair{f, std::sqrt(r.env.figures().stop_error_sq)};
  };
  const float m = Rig().airframe.mass;
  const float held[3] = {0.f, -m * kG * std::tan(tilt), 0.f};
  const auto [blind_fault, blind] = stop_error(tilt, nullptr);
  const auto [aware_fault, aware] = stop_error(tilt, held);
  EXPECT_EQ(blind_fault, nc::Fault::kPositionErrorLimit);
  EXPECT_EQ(aware_fault, nc::Fault::kNone);
  EXPECT_LT(aware, 0.3f * blind) << blind;
  const float level = stop_error(0.f, held).second;
  EXPECT_GT(level, 0.02f) << "a level vehicle drifts with the push until the cascade stops it";
  const float wild[3] = {0.f, -100.f * m * kG, 0.f}, half_g[3] = {0.f, -0.5f * m * kG, 0.f};
  EXPECT_FLOAT_EQ(stop_error(0.f, wild).second, stop_error(0.f, half_g).second);
  EXPECT_NEAR(stop_error(0.f, nullptr).second, 0.f, 1e-3f);
  // A new entry into the mode forgets it until the module sets it again.
  Rig r;
  r.env.set_external_force(held);
  r.env.reset(0.f);
  ASSERT_EQ(r.state(), nc::Fault::kNone);
  EXPECT_EQ(r.settle(r.hover()), nc::Fault::kNone);
  EXPECT_NEAR(std::sqrt(r.env.figures().stop_error_sq), 0.f, 1e-3f);
}

TEST(Envelope, SustainedThrustOutsideTheBand) {
  Rig r;
  r.configure(50.f);  // far above the floor (the takeoff point 51 m below)
  r.set("NN_MAX_POS_ERR", 100.f);
  r.set("NN_THR_MAX", 1.8f);
  r.set("NN_THR_MIN", 0.3f);
  r.set("NN_THR_TIME", 0.3f);
  // 1.7 x hover forever: inside.
  EXPECT_EQ(r.settle(1.7f * r.hover(), 2.f), nc::Fault::kNone);
  // 1.95 x hover: the filtered thrust (from hover) crosses 1.8 after tau ln(0.95 / 0.15), then 0.3 s more.
  r.configure(50.f);
  int steps = 0;
  nc::Fault f = nc::Fault::kNone;
  while (f == nc::Fault::kNone && steps < 2000) f = r.command(1.95f * r.hover()), ++steps;
  EXPECT_EQ(f, nc::Fault::kThrustEnvelope);
  const float t_cross = nc::kThrustFilterTau * std::log(0.95f / 0.15f);
  EXPECT_NEAR(steps * kDt, t_cross + 0.3f, 3 * kDt);
  // Back inside resets the timer: 0.2 s out, 0.1 s in, 0.2 s out is no fault.
  r.configure(50.f);
  EXPECT_EQ(r.settle(0.1f * r.hover(), 0.2f), nc::Fault::kNone);
  EXPECT_EQ(r.settle(r.hover(), 0.1f), nc::Fault::kNone);
  EXPECT_EQ(r.settle(0.1f * r.hover(), 0.2f), nc::Fault::kNone);
  EXPECT_EQ(r.settle(0.1f * r.hover(), 0.2f), nc::Fault::kThrustEnvelope);
}
