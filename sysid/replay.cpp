#include "sysid/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/thrust_curve.h"
#include "sim/motor_model.h"
#include "sim/vehicle.h"
#include "sysid/filter.h"

namespace nnfc::sysid {

Replay replay(const FlightData& d, const sim::RobotConfig& robot, double window_s, double cutoff_hz) {
  const size_t n = d.size();
  const double fs = 1.0 / d.dt;
  std::vector<double> w[3], a(n);
  for (int i = 0; i < 3; ++i) {
    w[i].resize(n);
    for (size_t k = 0; k < n; ++k) w[i][k] = d.gyro[k][i];
    w[i] = filtfilt_lowpass(w[i], cutoff_hz, fs);
  }
  for (size_t k = 0; k < n; ++k) a[k] = d.accel[k].z();
  a = filtfilt_lowpass(a, cutoff_hz, fs);
  // Rotor speeds along the whole log (the state at each window's start), with this robot's lag.
  const size_t m = robot.motors.size();
  std::vector<std::vector<double>> rotor(m, std::vector<double>(n));
  for (size_t j = 0; j < m; ++j) {
    const auto& mc = robot.motors[j];
    const double up = -std::expm1(-d.dt / mc.time_constant_up), down = -std::expm1(-d.dt / mc.time_constant_down);
    double r = std::sqrt(core::command_to_thrust_fraction(d.command[j][0], mc.thrust_curve_factor));
    for (size_t k = 0; k < n; ++k) {
      rotor[j][k] = r * mc.max_rotor_speed;
      const double rc = std::sqrt(core::command_to_thrust_fraction(d.command[j][k], mc.thrust_curve_factor));
      r += (rc - r) * (rc > r ? up : down);
    }
  }
  sim::SimOptions so;
  so.dt = d.dt / 2;  // two physics steps per log sample, as SITL runs
  so.ground = false;
  so.disturbances = false;
  sim::VehicleD v(robot, so);
  Replay out;
  const size_t per_window = std::max<size_t>(1, static_cast<size_t>(std::lround(window_s * fs)));
  size_t since = per_window;
  Eigen::Vector3d se(0, 0, 0);
  double sf = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!d.use[k]) {
      since = per_window;
      continue;
    }
    const bool start = since >= per_window;
    if (start) {
      sim::VehicleD::State s;
      s.position = Eigen::Vector3d(0, 0, -100);
      s.velocity = d.velocity[k];
      s.attitude = d.attitude[k];
      s.angular_velocity = Eigen::Vector3d(w[0][k], w[1][k], w[2][k]);
      for (size_t j = 0; j < m; ++j) s.rotor_speed[j] = rotor[j][k];
      v.reset(s);
      since = 0;
    }
    const auto st = v.state();
    const Eigen::Vector3d rl(w[0][k], w[1][k], w[2][k]);
    out.t.push_back(d.t[k]);
    out.rate_log.push_back(rl);
    out.rate_sim.push_back(st.angular_velocity);
    out.window_start.push_back(start);
    out.fz_log.push_back(a[k]);
    // At a window's start the simulator has not stepped yet: its specific force is the model's thrust now.
    double fz = v.specific_force_body().z();
    if (start) {
      double thrust = 0;
      for (size_t j = 0; j < m; ++j)
        thrust += sim::thrust_coefficient(robot.motors[j]) * rotor[j][k] * rotor[j][k] * -robot.motors[j].axis.z();
      fz = -thrust / robot.mass;
    }
    out.fz_sim.push_back(fz);
    se += (st.angular_velocity - rl).cwiseAbs2();
    sf += (fz - a[k]) * (fz - a[k]);
    for (size_t j = 0; j < m; ++j) v.set_command(static_cast<int>(j), d.command[j][k]);
    v.step();
    v.step();
    ++since;
  }
  const double cnt = std::max<double>(1.0, static_cast<double>(out.t.size()));
  out.rate_rms = (se / cnt).cwiseSqrt();
  out.fz_rms = std::sqrt(sf / cnt);
  return out;
}

plot::Figure replay_figure(const std::string& title, const Replay& id, const Replay& base, double excerpt_s) {
  plot::Figure fig;
  fig.title = title;
  fig.xlabel = "time [s] (simulator reset to the log at each grey line)";
  fig.axes_height = 180;
  // The excerpt: the first `excerpt_s` seconds of the longest run of consecutive samples.
  size_t best0 = 0, best1 = 0;
  for (size_t i = 0; i < id.t.size();) {
    size_t e = i + 1;
    while (e < id.t.size() && id.t[e] - id.t[e - 1] < 0.1) ++e;
    if (e - i > best1 - best0) best0 = i, best1 = e;
    i = e;
  }
  while (best1 > best0 && id.t[best1 - 1] - id.t[best0] > excerpt_s) --best1;
  auto slice = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin() + static_cast<long>(best0), v.begin() + static_cast<long>(best1));
  };
  const std::vector<double> t = slice(id.t);
  const char* names[3] = {"roll rate p", "pitch rate q", "yaw rate r"};
  for (int ax = 0; ax < 3; ++ax) {
    char b[160];
    std::snprintf(b, sizeof b, "%s [rad/s]: RMS error identified %.3f, base %.3f (whole log)", names[ax],
                  id.rate_rms[ax], base.rate_rms[ax]);
    auto& a = fig.add_axes(b);
    std::vector<double> l, s, s0;
    for (size_t i = best0; i < best1; ++i)
      l.push_back(id.rate_log[i][ax]), s.push_back(id.rate_sim[i][ax]), s0.push_back(base.rate_sim[i][ax]);
    a.add_series("log", t, l, plot::Color{20, 20, 20});
    a.add_series("simulated, identified", t, s, plot::palette(0));
    a.add_series("simulated, base", t, s0, plot::palette(1), true);
  }
  char b[160];
  std::snprintf(b, sizeof b, "body z specific force [m/s^2]: RMS error identified %.3f, base %.3f", id.fz_rms,
                base.fz_rms);
  auto& a = fig.add_axes(b);
  a.add_series("log", t, slice(id.fz_log), plot::Color{20, 20, 20});
  a.add_series("simulated, identified", t, slice(id.fz_sim), plot::palette(0));
  a.add_series("simulated, base", t, slice(base.fz_sim), plot::palette(1), true);
  for (size_t i = best0; i < best1; ++i)
    if (id.window_start[i] && i > best0)
      for (auto& ax : fig.axes) ax.add_band(id.t[i] - 0.004, id.t[i] + 0.004, plot::Color{200, 200, 200});
  return fig;
}

}  // namespace nnfc::sysid
