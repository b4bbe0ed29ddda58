#include "sysid/flight_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ulog/px4_signals.h"

namespace nnfc::sysid {
namespace {

// A 3-axis signal with its timestamps (s).
struct Series3 {
  std::string from;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> v;
  double rate() const { return t.size() > 1 ? static_cast<double>(t.size() - 1) / (t.back() - t.front()) : 0; }
};

// Keeps only strictly increasing timestamps (a log may repeat one).
void monotonic(Series3& s) {
  size_t w = 0;
  for (size_t i = 0; i < s.t.size(); ++i) {
    if (w > 0 && !(s.t[i] > s.t[w - 1])) continue;
    s.t[w] = s.t[i], s.v[w] = s.v[i], ++w;
  }
  s.t.resize(w), s.v.resize(w);
}

std::optional<Series3> series3(const ulog::Topic* tp, const std::string& x, const std::string& y, const std::string& z,
                               const char* stamp = "timestamp", const char* relative = nullptr) {
  if (tp == nullptr || tp->size() < 2 || !tp->has(x) || !tp->has(y) || !tp->has(z)) return std::nullopt;
  Series3 s;
  s.from = tp->name();
  if (tp->multi_id()) {
    s.from += '[';
    s.from += std::to_string(tp->multi_id());
    s.from += ']';
  }
  s.from += '.';
  s.from.append(x, 0, x.find_first_of("[."));
  if (x.find('[') != std::string::npos) s.from += "[]";
  const ulog::Leaf &lx = tp->leaf(x), &ly = tp->leaf(y), &lz = tp->leaf(z);
  const ulog::Leaf* ls = tp->has(stamp) ? &tp->leaf(stamp) : nullptr;
  const ulog::Leaf* lr = relative && tp->has(relative) ? &tp->leaf(relative) : nullptr;
  for (size_t i = 0; i < tp->size(); ++i) {
    double t = ls ? tp->value(i, *ls) : static_cast<double>(tp->timestamp_us(i));
    if (lr) {
      const double rel = tp->value(i, *lr);
      if (std::abs(rel) >= 2147483647.0) continue;  // PX4: relative timestamp invalid
      t += rel;
    }
    if (!(t > 0)) t = static_cast<double>(tp->timestamp_us(i));
    const Eigen::Vector3d v(tp->value(i, lx), tp->value(i, ly), tp->value(i, lz));
    if (!v.allFinite()) continue;
    s.t.push_back(t * 1e-6);
    s.v.push_back(v);
  }
  monotonic(s);
  if (s.t.size() < 2) return std::nullopt;
  return s;
}

// The first candidate with at least 100 Hz, else the fastest.
std::optional<Series3> pick(std::vector<std::optional<Series3>> c) {
  std::optional<Series3> best;
  for (auto& s : c) {
    if (!s) continue;
    if (s->rate() >= 100) return s;
    if (!best || s->rate() > best->rate()) best = s;
  }
  return best;
}

// Linear interpolation of a series at increasing times, with a moving cursor.
struct Interp {
  const std::vector<double>& t;
  size_t i = 0;
  template <class V>
  V at(const std::vector<V>& v, double x) {
    while (i + 2 < t.size() && t[i + 1] <= x) ++i;
    if (x <= t.front()) return v.front();
    if (x >= t.back()) return v.back();
    const double a = (x - t[i]) / (t[i + 1] - t[i]);
    return v[i] * (1 - a) + v[i + 1] * a;
  }
};

std::string rate_text(double hz) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f Hz", hz);
  return b;
}

}  // namespace

FlightData load_flight(const ulog::Log& log, const std::string& source, const FlightDataOptions& o) {
  FlightData d;
  d.source = source;
  auto fail = [&](const std::string& what) { throw std::runtime_error(source + ": " + what); };

  std::optional<ulog::MotorCommands> mc;
  try {
    mc = ulog::motor_commands(log, o.motors, o.channels);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (!mc || mc->t_s.size() < 2)
    fail("no motor commands: the log has neither actuator_motors nor actuator_outputs data");
  if (static_cast<int>(mc->command.size()) != o.motors)
    fail("expected " + std::to_string(o.motors) + " motor channels");

  const ulog::Topic* sc = log.find("sensor_combined");
  auto gyro = pick({series3(log.find("sensor_gyro"), "x", "y", "z", "timestamp_sample"),
                    series3(sc, "gyro_rad[0]", "gyro_rad[1]", "gyro_rad[2]"),
                    series3(log.find("vehicle_angular_velocity"), "xyz[0]", "xyz[1]", "xyz[2]", "timestamp_sample"),
                    series3(log.find("vehicle_attitude"), "rollspeed", "pitchspeed", "yawspeed")});
  if (!gyro) fail("no angular rates: the log has none of sensor_gyro, sensor_combined, vehicle_angular_velocity");
  auto accel = pick({series3(log.find("sensor_accel"), "x", "y", "z", "timestamp_sample"),
                     series3(sc, "accelerometer_m_s2[0]", "accelerometer_m_s2[1]", "accelerometer_m_s2[2]", "timestamp",
                             "accelerometer_timestamp_relative")});

  // Attitude: q = (w, x, y, z), body FRD -> world NED.
  std::vector<double> qt;
  std::vector<Eigen::Vector4d> qv;
  if (const ulog::Topic* va = log.find("vehicle_attitude"); va != nullptr && va->size() > 1 && va->has("q[3]")) {
    const ulog::Leaf* l[4] = {&va->leaf("q[0]"), &va->leaf("q[1]"), &va->leaf("q[2]"), &va->leaf("q[3]")};
    for (size_t i = 0; i < va->size(); ++i) {
      Eigen::Vector4d q(va->value(i, *l[0]), va->value(i, *l[1]), va->value(i, *l[2]), va->value(i, *l[3]));
      const double t = static_cast<double>(va->timestamp_us(i)) * 1e-6;
      if (!q.allFinite() || q.norm() < 0.5 || (!qt.empty() && !(t > qt.back()))) continue;
      if (!qv.empty() && qv.back().dot(q) < 0) q = -q;  // same hemisphere, so interpolation is short
      qt.push_back(t);
      qv.push_back(q.normalized());
    }
  }
  // Velocity and height.
  const ulog::Topic* lp = log.find("vehicle_local_position");
  std::optional<Series3> vel, pos;
  if (lp != nullptr) {
    vel = series3(lp, "vx", "vy", "vz");
    pos = series3(lp, "x", "y", "z");
    if (vel && lp->has("v_z_valid")) {  // an estimator that never had a velocity says so
      const auto valid = lp->series("v_z_valid");
      if (std::count(valid.begin(), valid.end(), 1.0) < static_cast<long>(valid.size() / 2)) vel.reset();
    }
  }

  // The grid: the gyro's own sample times' mean step, over the span where commands and rates overlap.
  const double t0 = std::max(gyro->t.front(), mc->t_s.front()), t1 = std::min(gyro->t.back(), mc->t_s.back());
  if (!(t1 - t0 > o.min_segment_s))
    fail("the motor commands and angular rates overlap for less than " + std::to_string(o.min_segment_s) + " s");
  d.dt = 1.0 / gyro->rate();
  const size_t n = static_cast<size_t>(std::floor((t1 - t0) / d.dt)) + 1;
  const double tlog0 = static_cast<double>(log.start_timestamp_us()) * 1e-6;
  d.command.assign(static_cast<size_t>(o.motors), std::vector<double>(n));
  std::vector<bool> armed(n, false);
  d.t.resize(n), d.gyro.resize(n), d.accel.resize(n, Eigen::Vector3d(0, 0, -9.80665));
  d.attitude.resize(n, Eigen::Quaterniond::Identity()), d.velocity.resize(n, Eigen::Vector3d::Zero());
  std::vector<double> height(n, 0.0);
  Interp ig{gyro->t};
  std::optional<Interp> ia, iq, iv, ip;
  if (accel) ia.emplace(Interp{accel->t});
  if (qt.size() > 1) iq.emplace(Interp{qt});
  if (vel) iv.emplace(Interp{vel->t});
  if (pos) ip.emplace(Interp{pos->t});
  size_t cm = 0;  // the command in force: the last one published at or before the sample
  double z_ground = NAN;
  for (size_t k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) * d.dt;
    d.t[k] = t - tlog0;
    while (cm + 1 < mc->t_s.size() && mc->t_s[cm + 1] <= t + 1e-7) ++cm;
    bool all_on = true;
    for (int j = 0; j < o.motors; ++j) {
      d.command[static_cast<size_t>(j)][k] = mc->command[static_cast<size_t>(j)][cm];
      all_on = all_on && mc->armed[static_cast<size_t>(j)][cm];
    }
    armed[k] = all_on;
    d.gyro[k] = ig.at(gyro->v, t);
    if (ia) d.accel[k] = ia->at(accel->v, t);
    if (iq) {
      const Eigen::Vector4d q = iq->at(qv, t).normalized();
      d.attitude[k] = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    }
    if (iv) d.velocity[k] = iv->at(vel->v, t);
    if (ip) {
      height[k] = -ip->at(pos->v, t).z();
      if (std::isnan(z_ground) && !armed[k]) z_ground = height[k];
    }
  }
  d.has_accel = accel.has_value();
  d.has_attitude = qt.size() > 1;
  d.has_velocity = vel.has_value();
  d.command_rate_hz = static_cast<double>(mc->t_s.size() - 1) / (mc->t_s.back() - mc->t_s.front());
  d.gyro_rate_hz = gyro->rate();
  d.accel_rate_hz = accel ? accel->rate() : 0;
  d.sources.push_back("motor commands: " + mc->from + ", " + rate_text(d.command_rate_hz));
  d.sources.push_back("angular rates: " + gyro->from + ", " + rate_text(gyro->rate()));
  d.sources.push_back(accel ? "acceleration: " + accel->from + ", " + rate_text(accel->rate())
                            : "acceleration: none in the log");
  d.sources.push_back(d.has_attitude ? "attitude: vehicle_attitude.q" : "attitude: none in the log");
  d.sources.push_back(d.has_velocity ? "velocity: vehicle_local_position.v[xyz]" : "velocity: none (or never valid)");

  // Airborne: the land detector where the log has one, else armed and above the take-off point.
  std::vector<bool> air(n, false);
  const ulog::Topic* ld = log.find("vehicle_land_detected");
  if (ld != nullptr && ld->size() > 0 && ld->has("landed")) {
    const auto tl = ld->times_s();
    const auto landed = ld->series("landed");
    size_t c = 0;
    for (size_t k = 0; k < n; ++k) {
      const double t = d.t[k] + tlog0;
      while (c + 1 < tl.size() && tl[c + 1] <= t) ++c;
      air[k] = armed[k] && tl[c] <= t && landed[c] == 0;
    }
    d.sources.push_back("airborne: vehicle_land_detected.landed, motors on");
  } else if (pos) {
    if (std::isnan(z_ground)) z_ground = height.front();
    for (size_t k = 0; k < n; ++k) air[k] = armed[k] && height[k] - z_ground > o.min_height_m;
    char b[128];
    std::snprintf(b, sizeof b, "airborne: motors on and %.2f m above the take-off point (no land detector)",
                  o.min_height_m);
    d.sources.push_back(b);
  } else {
    air = armed;
    d.sources.push_back("airborne: motors on (no land detector, no position: ground contact not excluded)");
  }
  // Trimmed stretches of at least min_segment_s.
  d.use.assign(n, false);
  const size_t trim = static_cast<size_t>(std::lround(o.trim_s / d.dt));
  const size_t min_len = static_cast<size_t>(std::lround(o.min_segment_s / d.dt));
  for (size_t k = 0; k < n;) {
    if (!air[k]) {
      ++k;
      continue;
    }
    size_t e = k;
    while (e < n && air[e]) ++e;
    if (e - k > 2 * trim + min_len)
      for (size_t i = k + trim; i < e - trim; ++i) d.use[i] = true;
    k = e;
  }
  d.airborne_s = static_cast<double>(std::count(d.use.begin(), d.use.end(), true)) * d.dt;
  return d;
}

}  // namespace nnfc::sysid
