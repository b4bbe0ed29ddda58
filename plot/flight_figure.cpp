#include "flight_figure.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ulog/px4_signals.h"

namespace nnfc::plot {

namespace {

constexpr Color kSetpoint{20, 20, 20};
// Tints for the neural intervals of flight 0, 1, 2 ...
constexpr Color kTints[] = {{198, 219, 239}, {253, 208, 162}, {199, 233, 192}, {218, 218, 235}};

std::vector<double> rel_times(const ulog::Log& log, const ulog::Topic& t) {
  std::vector<double> s = t.times_s();
  const double t0 = static_cast<double>(log.start_timestamp_us()) * 1e-6;
  for (double& v : s) v -= t0;
  return s;
}

// Field `path` of topic `name`, or nothing if the log lacks either.
bool series_of(const ulog::Log& log, const char* topic, const std::string& path, std::vector<double>& t,
               std::vector<double>& v) {
  const ulog::Topic* tp = log.find(topic);
  if (tp == nullptr || tp->empty() || !tp->has(path)) return false;
  t = rel_times(log, *tp);
  v = tp->series(path);
  return true;
}

}  // namespace

std::vector<std::pair<double, double>> mode_intervals(const ulog::Log& log, const std::string& mode_name) {
  std::vector<std::pair<double, double>> out;
  const ulog::Topic* st = log.find("vehicle_status");
  if (st == nullptr || st->empty() || !st->has("nav_state_name")) return out;
  const ulog::Leaf& name = st->leaf("nav_state_name");
  const std::vector<double> t = rel_times(log, *st);
  // The end of the log: the last timestamp of any topic.
  double end = t.back();
  for (const auto& tp : log.topics())
    if (!tp.empty())
      end = std::max(end, static_cast<double>(tp.timestamp_us(tp.size() - 1)) * 1e-6 -
                              static_cast<double>(log.start_timestamp_us()) * 1e-6);
  bool in = false;
  double start = 0;
  for (size_t i = 0; i < st->size(); ++i) {
    const bool now = st->string_value(i, name) == mode_name;
    if (now && !in) start = t[i];
    if (!now && in) out.push_back({start, t[i]});
    in = now;
  }
  if (in) out.push_back({start, end});
  return out;
}

Figure flight_figure(const std::vector<FlightLog>& flights, const std::string& motor_note) {
  if (flights.empty()) throw std::invalid_argument("flight figure: no logs");
  Figure fig;
  fig.title = flights.size() == 1 ? "Flight: " + flights[0].label : "Flights: ";
  if (flights.size() > 1)
    for (size_t i = 0; i < flights.size(); ++i) fig.title += (i ? " vs " : "") + flights[i].label;
  fig.xlabel = "time [s]";
  fig.axes_height = 200;
  const bool many = flights.size() > 1;
  fig.add_axes("x [m] (NED) and setpoint (black dashed); shaded: neural mode");
  fig.add_axes("y [m] (NED)");
  fig.add_axes("z [m] (NED, down)");
  fig.add_axes("velocity [m/s] (NED)");
  fig.add_axes(motor_note.empty() ? "motor commands [0..1]" : "motor commands [0..1]; " + motor_note);
  Axes* pos[3] = {&fig.axes[0], &fig.axes[1], &fig.axes[2]};  // taken after the last add_axes
  Axes& vel = fig.axes[3];
  Axes& mot = fig.axes[4];
  const char* axis_names[3] = {"x", "y", "z"};

  for (size_t fi = 0; fi < flights.size(); ++fi) {
    const ulog::Log& log = *flights[fi].log;
    const std::string tag = many ? flights[fi].label + " " : "";
    const bool dashed = fi % 2 == 1;  // the second flight dashed, so overlays stay readable
    if (log.find("vehicle_local_position") == nullptr || log.topic("vehicle_local_position").empty())
      throw std::runtime_error(flights[fi].label + ": no vehicle_local_position data, nothing to plot");
    for (const auto& [t0, t1] : mode_intervals(log, "neural"))
      for (Axes* ax : {pos[0], pos[1], pos[2], &vel, &mot}) ax->add_band(t0, t1, kTints[fi % 4], many ? 0.6 : 1.0);

    std::vector<double> t, v;
    // PX4 logs without a horizontal fix (no GPS, no vision) hold x = y = 0 with xy_valid false: say so
    // rather than draw a flat line.
    const ulog::Topic& lp = log.topic("vehicle_local_position");
    bool xy_valid = true;
    if (lp.has("xy_valid")) {
      xy_valid = false;
      for (double x : lp.series("xy_valid")) xy_valid |= x != 0;
    }
    for (int k = 0; k < 3; ++k) {
      if (k < 2 && !xy_valid) {
        pos[k]->title +=
            k == 0 ? " -- not valid in " + flights[fi].label + " (xy_valid false: no horizontal fix)" : " -- not valid";
        continue;
      }
      if (series_of(log, "vehicle_local_position", axis_names[k], t, v))
        pos[k]->add_series(many ? flights[fi].label : axis_names[k], t, v, palette(fi), dashed);
      if (series_of(log, "trajectory_setpoint", "position[" + std::to_string(k) + "]", t, v)) {
        Series& sp = pos[k]->add_series(fi == 0 ? "setpoint" : "", t, v, kSetpoint, true);
        sp.width = 1.5;
        sp.steps = true;
      }
    }
    const char* vnames[3] = {"vx", "vy", "vz"};
    for (int k = 0; k < 3; ++k)
      if (series_of(log, "vehicle_local_position", vnames[k], t, v))
        vel.add_series(tag + vnames[k], t, v, palette(static_cast<size_t>(k) + 3 * fi), dashed);
    // Motors: as many as ever commanded above zero (PX4's actuator_motors has 8 or 12 slots).
    const ulog::Topic* am = log.find("actuator_motors");
    const ulog::Topic* ao = log.find("actuator_outputs");
    if ((am == nullptr || am->empty()) && ao != nullptr && !ao->empty()) {
      // PX4's PWM outputs, normalized by the log's PWM range: every channel the log drives at all.
      std::vector<int> driven;
      for (int c = 0; c < 16 && ao->has("output[" + std::to_string(c) + "]"); ++c) {
        bool any = false;
        for (double x : ao->series("output[" + std::to_string(c) + "]")) any |= std::isfinite(x) && x != 0;
        if (any) driven.push_back(c);
      }
      if (!driven.empty()) {
        const auto mc = ulog::motor_commands(log, static_cast<int>(driven.size()), driven);
        std::vector<double> tt = rel_times(log, *ao);
        for (size_t j = 0; j < driven.size(); ++j)
          mot.add_series(tag + "out" + std::to_string(driven[j] + 1), tt, mc->command[j], palette(j + 4 * fi), dashed)
              .width = 1.5;
        if (fi == 0) mot.title += " -- " + mc->from + "; below min: off";
      }
    }
    if (am != nullptr && !am->empty()) {
      for (int m = 0; m < 12; ++m) {
        const std::string path = "control[" + std::to_string(m) + "]";
        if (!am->has(path)) break;
        std::vector<double> c = am->series(path);
        bool used = false;
        for (double x : c) used |= std::isfinite(x) && x != 0;
        if (!used) continue;
        for (double& x : c)
          if (std::isnan(x)) x = 0;  // NaN is PX4's "disarmed": the motor is off
        mot.add_series(tag + "m" + std::to_string(m + 1), rel_times(log, *am), std::move(c),
                       palette(static_cast<size_t>(m) + 4 * fi), dashed)
            .width = 1.5;
      }
    }
  }
  add_attitude_panels(fig, flights);
  return fig;
}

void add_attitude_panels(Figure& fig, const std::vector<FlightLog>& flights) {
  Axes att, rates;
  att.title = "attitude [deg]: roll, pitch, yaw (vehicle_attitude)";
  rates.title = "body rates [rad/s]";
  const bool many = flights.size() > 1;
  for (size_t fi = 0; fi < flights.size(); ++fi) {
    const ulog::Log& log = *flights[fi].log;
    const std::string tag = many ? flights[fi].label + " " : "";
    const bool dashed = fi % 2 == 1;
    if (const ulog::Topic* va = log.find("vehicle_attitude"); va != nullptr && !va->empty() && va->has("q[3]")) {
      const auto w = va->series("q[0]"), x = va->series("q[1]"), y = va->series("q[2]"), z = va->series("q[3]");
      std::vector<double> roll(w.size()), pitch(w.size()), yaw(w.size());
      constexpr double deg = 180.0 / 3.14159265358979323846;
      for (size_t i = 0; i < w.size(); ++i) {  // ZYX Euler angles of body FRD -> world NED
        roll[i] = std::atan2(2 * (w[i] * x[i] + y[i] * z[i]), 1 - 2 * (x[i] * x[i] + y[i] * y[i])) * deg;
        pitch[i] = std::asin(std::clamp(2 * (w[i] * y[i] - z[i] * x[i]), -1.0, 1.0)) * deg;
        yaw[i] = std::atan2(2 * (w[i] * z[i] + x[i] * y[i]), 1 - 2 * (y[i] * y[i] + z[i] * z[i])) * deg;
      }
      const auto t = rel_times(log, *va);
      att.add_series(tag + "roll", t, roll, palette(3 * fi), dashed);
      att.add_series(tag + "pitch", t, pitch, palette(3 * fi + 1), dashed);
      att.add_series(tag + "yaw", t, yaw, palette(3 * fi + 2), dashed);
    }
    // Rates: the controllers' (vehicle_angular_velocity), else what older PX4 logs hold.
    struct Source {
      const char* topic;
      const char* f[3];
    };
    const Source sources[] = {{"vehicle_angular_velocity", {"xyz[0]", "xyz[1]", "xyz[2]"}},
                              {"vehicle_attitude", {"rollspeed", "pitchspeed", "yawspeed"}},
                              {"sensor_combined", {"gyro_rad[0]", "gyro_rad[1]", "gyro_rad[2]"}}};
    for (const auto& src : sources) {
      const ulog::Topic* tp = log.find(src.topic);
      if (tp == nullptr || tp->empty() || !tp->has(src.f[0])) continue;
      const auto t = rel_times(log, *tp);
      const char* names[3] = {"p", "q", "r"};
      for (int k = 0; k < 3; ++k)
        rates.add_series(tag + names[k], t, tp->series(src.f[k]), palette(3 * fi + static_cast<size_t>(k)), dashed)
            .width = 1.5;
      if (fi == 0) rates.title += std::string(" (") + src.topic + ")";
      break;
    }
  }
  const auto& bands = fig.axes.empty() ? std::vector<Band>{} : fig.axes.front().bands;
  for (Axes* a : {&att, &rates}) {
    if (a->series.empty()) continue;
    a->bands = bands;
    fig.axes.push_back(std::move(*a));
  }
}

}  // namespace nnfc::plot
