#include "sitl/square_flight.h"

#include <algorithm>
#include <chrono>
#include <vector>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace nnfc::sitl {

namespace {
using msg::vehicle_command_ack_s;
using msg::vehicle_command_s;

bool ok(const vehicle_command_ack_s& a) { return a.result == vehicle_command_ack_s::kAccepted; }

double dist(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += double(a[i] - b[i]) * double(a[i] - b[i]);
  return std::sqrt(s);
}
}  // namespace

SquareFlight fly_square(Sitl& sitl, const SquareFlightOptions& opt) {
  SquareFlight flight;
  for (int i = 0; i < sitl.commander().mode_count(); ++i) flight.mode_names.push_back(sitl.commander().mode(i).name());
  SquareSummary& sum = flight.summary;
  const auto wall0 = std::chrono::steady_clock::now();
  const double t0 = sitl.time();
  double next_record = t0;
  int last_nav = -1;
  bool last_failsafe = false;
  double square_t0 = -1;  // sim time of the mission start once it started
  uint32_t motors_seen = sitl.topics().actuator_motors.generation();
  const int motor_count = static_cast<int>(sitl.applied_commands().size());
  sitl.add_step_observer([&](const Sitl& s) {
    auto& t = sitl.topics();
    if (t.actuator_motors.generation() != motors_seen) {
      motors_seen = t.actuator_motors.generation();
      const auto& ms = t.mission_status.latest();
      if (square_t0 >= 0 && t.mission_status.published() && ms.running && !ms.finished) {
        const auto& m = t.actuator_motors.latest();
        std::vector<float> u(static_cast<size_t>(motor_count));
        for (int j = 0; j < motor_count; ++j)
          u[static_cast<size_t>(j)] = std::isfinite(m.control[j]) ? m.control[j] : 0.f;
        flight.commands.push_back(std::move(u));
        flight.command_times.push_back(s.time() - square_t0);
      }
    }
    const auto& st = t.vehicle_status.latest();
    if (st.failsafe && (!last_failsafe || st.nav_state != last_nav)) {
      ++sum.failsafes;
      char when[32];
      std::snprintf(when, sizeof when, "%.2f s -> ", s.time() - t0);
      sum.failsafe_events.push_back(when + std::string(st.nav_state_name) + ": " + st.failsafe_reason);
    }
    last_failsafe = st.failsafe;
    last_nav = st.nav_state;
    if (s.vehicle().crashed()) sum.crashed = true;
    if (s.time() + 1e-9 < next_record) return;
    next_record += opt.record_interval;
    FlightSample f;
    f.t = s.time() - t0;
    const auto x = s.vehicle().state();
    for (int i = 0; i < 3; ++i) {
      f.position[i] = x.position[i];
      f.velocity[i] = x.velocity[i];
      f.angular_velocity[i] = x.angular_velocity[i];
      f.setpoint[i] = t.trajectory_setpoint.latest().position[i];
    }
    f.attitude = {x.attitude.w(), x.attitude.x(), x.attitude.y(), x.attitude.z()};
    const auto& applied = s.applied_commands();
    for (size_t j = 0; j < applied.size() && j < 8; ++j) f.motors[j] = applied[j];
    f.nav_state = st.nav_state;
    f.armed = st.arming_state == msg::vehicle_status_s::kArmingStateArmed;
    const auto& ms = t.mission_status.latest();
    f.mission_segment = (t.mission_status.published() && ms.running) ? ms.segment : -1;
    flight.samples.push_back(f);
  });

  auto fail = [&](const std::string& why) {
    sum.failure = why;
    sum.flight_time = sitl.time() - t0;
    sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    sum.realtime_factor = sum.wall_time > 0 ? sum.flight_time / sum.wall_time : 0;
    return flight;
  };
  // Let the estimator see a few estimates before arming.
  sitl.run_for(0.5);
  auto a = sitl.command(vehicle_command_s::kComponentArmDisarm, 1.f);
  if (!ok(a)) return fail(std::string("arming refused: ") + a.reason);
  a = sitl.command(vehicle_command_s::kNavTakeoff, 0, 0, opt.takeoff_altitude);
  if (!ok(a)) return fail(std::string("takeoff refused: ") + a.reason);
  auto& cmdr = sitl.commander();
  if (!sitl.run_until([&] { return cmdr.current_mode() == commander::Commander::kPositionMode; }, 20.0))
    return fail("takeoff did not reach its altitude within 20 s");
  sitl.run_for(opt.hover_before);
  a = sitl.set_mode(opt.flight_mode);
  if (!ok(a)) return fail("mode '" + opt.flight_mode + "' refused: " + a.reason);
  square_t0 = sitl.time();
  a = sitl.command(vehicle_command_s::kMissionStart);
  if (!ok(a)) return fail(std::string("mission start refused: ") + a.reason);
  const size_t mission_first = flight.samples.size();
  const double mission_t0 = sitl.time() - t0;
  setpoint_square::Mission timeline;
  if (!setpoint_square::mission_from_params(sitl.params(), &timeline)) return fail("the board has no mission module");
  const auto& ms_topic = sitl.topics().mission_status;
  if (!sitl.run_until([&] { return ms_topic.latest().finished; }, timeline.duration() + 10.0))
    return fail("mission did not finish");
  const size_t mission_last = flight.samples.size();
  if (const auto& hte = sitl.topics().hover_thrust_estimate; hte.published()) {
    sum.thrust_ratio = hte.latest().thrust_ratio;
    sum.thrust_ratio_valid = hte.latest().valid;
  }
  a = sitl.set_mode("position");
  if (!ok(a)) return fail(std::string("position mode refused: ") + a.reason);
  a = sitl.command(vehicle_command_s::kNavLand);
  if (!ok(a)) return fail(std::string("land refused: ") + a.reason);
  if (!sitl.run_until([&] { return !cmdr.armed(); }, 30.0)) return fail("did not land and disarm within 30 s");
  sitl.run_for(0.2);

  sum.scored = true;
  // Scores over the mission: setpoint timeline recomputed from the mission's start (the published one is
  // the same, on its 10 Hz or 50 Hz grid).
  double se = 0;
  size_t n = 0;
  double hover_se = 0;
  size_t hover_n = 0;
  sum.reach_time.fill(-1);
  sum.overshoot.fill(0);
  setpoint_square::Mission mission;
  setpoint_square::mission_from_params(sitl.params(), &mission);
  sum.figure_eight = mission.shape == setpoint_square::Mission::kFigureEight;
  const double grid = mission.interval_us() * 1e-6;
  std::vector<double> head_sum(static_cast<size_t>(mission.segments()), 0.0);
  std::vector<int> head_n(head_sum.size(), 0);
  for (size_t i = mission_first; i < mission_last; ++i) {
    const auto& f = flight.samples[i];
    const double tm = f.t - mission_t0;
    if (tm < 0 || tm >= mission.duration()) continue;
    const double tick = std::floor(tm / grid + 1e-9) * grid;
    std::array<float, 3> sp, vff, aff;
    const int seg = setpoint_square::mission_setpoint(mission, float(tick), sp.data(), vff.data(), aff.data());
    const double e = dist(f.position, sp);
    se += e * e;
    ++n;
    sum.max_error = std::max(sum.max_error, e);
    const double seg_start = seg == 0 ? 0.0 : mission.segment_end(seg - 1);
    const double ts = tm - seg_start;
    if (seg == 0 && ts >= 1.0) {
      hover_se += e * e;
      ++hover_n;
    }
    // Heading error over the last 2 s of each segment (NED yaw from the attitude).
    if (tm >= mission.segment_end(seg) - opt.hold_window) {
      const auto& q = f.attitude;
      const double yaw = std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
      head_sum[static_cast<size_t>(seg)] += std::abs(std::remainder(yaw - mission.yaw, 2 * M_PI)) * 180.0 / M_PI;
      ++head_n[static_cast<size_t>(seg)];
    }
    if (!sum.figure_eight && seg >= 1) {
      if (sum.reach_time[seg - 1] < 0 && e < 0.1) sum.reach_time[seg - 1] = ts;
      std::array<float, 3> prev;
      setpoint_square::square_setpoint(float((seg - 1) * mission.period), mission.d, mission.period, mission.altitude,
                                       mission.clockwise, prev.data(), nullptr);
      double dir[3], len = 0;
      for (int k = 0; k < 3; ++k) dir[k] = sp[k] - prev[k], len += dir[k] * dir[k];
      len = std::sqrt(len);
      if (len > 1e-6) {
        double past = 0;
        for (int k = 0; k < 3; ++k) past += (f.position[k] - sp[k]) * dir[k] / len;
        sum.overshoot[seg - 1] = std::max(sum.overshoot[seg - 1], past);
      }
    }
  }
  for (size_t k = 0; k < head_sum.size(); ++k)
    sum.heading_error_deg.push_back(head_n[k] ? head_sum[k] / head_n[k] : NAN);
  sum.rmse = n ? std::sqrt(se / n) : 0;
  sum.hover_error = hover_n ? std::sqrt(hover_se / hover_n) : 0;
  for (double o : sum.overshoot) sum.max_overshoot = std::max(sum.max_overshoot, o);
  sum.flight_time = sitl.time() - t0;
  sum.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  sum.realtime_factor = sum.wall_time > 0 ? sum.flight_time / sum.wall_time : 0;
  // Actuation quality over the square, at the command rate.
  {
    const auto& ct = flight.command_times;
    const double rate = ct.size() > 1 ? static_cast<double>(ct.size() - 1) / (ct.back() - ct.front()) : 0;
    std::vector<metrics::Window> holds;
    for (int seg = 0; seg < mission.segments(); ++seg) {
      if (mission.shape == setpoint_square::Mission::kFigureEight && seg == 1) continue;  // moving: not a hold
      const double end = mission.segment_end(seg), begin = end - opt.hold_window;
      metrics::Window w{ct.size(), ct.size()};
      for (size_t k = 0; k < ct.size(); ++k) {
        if (ct[k] >= begin && w.first == ct.size()) w.first = k;
        if (ct[k] < end) w.last = k + 1;
      }
      if (w.first < w.last) holds.push_back(w);
    }
    sum.actuation = metrics::actuation_quality(flight.commands, rate, holds);
  }
  sum.completed = !sum.crashed && sitl.vehicle().on_ground();
  if (!sum.completed) sum.failure = sum.crashed ? "crashed" : "disarmed but not on the ground";
  return flight;
}

void write_flight_csv(const SquareFlight& flight, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,sp_x,sp_y,sp_z,m1,m2,m3,m4,m5,m6,m7,m8,armed,mode,mission_segment\n";
  for (const auto& f : flight.samples) {
    out << f.t;
    for (float v : f.position) out << ',' << v;
    for (float v : f.velocity) out << ',' << v;
    for (float v : f.attitude) out << ',' << v;
    for (float v : f.angular_velocity) out << ',' << v;
    for (float v : f.setpoint) out << ',' << v;
    for (float v : f.motors) out << ',' << v;
    out << ',' << int(f.armed) << ','
        << (f.nav_state < int(flight.mode_names.size()) ? flight.mode_names[f.nav_state] : std::string("?")) << ','
        << f.mission_segment << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

SquareStats square_stats(const std::vector<SquareSummary>& flights) {
  SquareStats r;
  double rmse = 0, overshoot = 0, hover = 0, hold_std = 0, hold_std_worst = 0, change = 0, smooth = 0, saturated = 0,
         max_change = 0;
  for (const auto& s : flights) {
    ++r.flights;
    r.failsafes += s.failsafes;
    r.crashes += s.crashed;
    if (!s.completed) {  // its figures are unscored or cut short: not a zero in the means
      if (!r.failed++) r.failure = s.failure;
      continue;
    }
    ++r.finished;
    rmse += s.rmse;
    overshoot = std::max(overshoot, s.max_overshoot);
    hover += s.hover_error;
    hold_std += s.actuation.hold_std;
    hold_std_worst = std::max(hold_std_worst, s.actuation.hold_std_max);
    change += s.actuation.mean_abs_change;
    smooth += s.actuation.smoothness;
    saturated += s.actuation.saturated_fraction;
    max_change = std::max(max_change, s.actuation.max_abs_change);
  }
  if (!r.finished) return r;
  const double k = 1.0 / r.finished;
  r.rmse = rmse * k, r.overshoot = overshoot, r.hover = hover * k, r.hold_std = hold_std * k;
  r.hold_std_worst = hold_std_worst, r.change = change * k, r.smooth = smooth * k;
  r.saturated = saturated * k, r.max_change = max_change;
  return r;
}

}  // namespace nnfc::sitl
