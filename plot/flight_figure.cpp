#include "flight_figure.h"

#include <cmath>
#include <stdexcept>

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
    if (!tp.empty()) end = std::max(end, static_cast<double>(tp.timestamp_us(tp.size() - 1)) * 1e-6 - static_cast<double>(log.start_timestamp_us()) * 1e-6);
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
    for (int k = 0; k < 3; ++k) {
      if (series_of(log, "vehicle_local_position", axis_names[k], t, v))
        pos[k]->add_series(many ? flights[fi].label : axis_names[k], t, v, palette(fi), dashed);
      if (series_of(log, "trajectory_setpoint", "position[" + std::to_string(k) + "]", t, v))
      {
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
                       palette(static_cast<size_t>(m) + 4 * fi), dashed).width = 1.5;
      }
    }
  }
  return fig;
}

}  // namespace nnfc::plot
