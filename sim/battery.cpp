#include "sim/battery.h"

#include <algorithm>
#include <cmath>

namespace nnfc::sim {

namespace {
// A typical LiPo cell at rest: (state of charge, V), linear in between.
constexpr double kCurve[][2] = {{0.00, 3.27}, {0.05, 3.61}, {0.10, 3.69}, {0.15, 3.71}, {0.20, 3.73},
                                {0.30, 3.77}, {0.40, 3.79}, {0.50, 3.82}, {0.60, 3.87}, {0.70, 3.92},
                                {0.80, 3.97}, {0.90, 4.06}, {1.00, 4.20}};
constexpr double kAirDensity = 1.225;  // kg/m^3, sea level
constexpr double kPi = 3.14159265358979323846;
}  // namespace

BatteryModel::BatteryModel(const BatteryConfig& config) : config_(config) {
  soc_ = std::clamp(config_.initial_charge, 0.0, 1.0);
  step(0, {});
}

double BatteryModel::open_circuit_cell_voltage(double soc) {
  soc = std::clamp(soc, 0.0, 1.0);
  constexpr int n = sizeof kCurve / sizeof kCurve[0];
  for (int i = 1; i < n; ++i) {
    if (soc <= kCurve[i][0]) {
      const double f = (soc - kCurve[i - 1][0]) / (kCurve[i][0] - kCurve[i - 1][0]);
      return kCurve[i - 1][1] + f * (kCurve[i][1] - kCurve[i - 1][1]);
    }
  }
  return kCurve[n - 1][1];
}

double BatteryModel::motor_power(double thrust_n) const {
  if (!(thrust_n > 0)) return 0;
  const double area = kPi * 0.25 * config_.propeller_diameter_m * config_.propeller_diameter_m;
  return std::pow(thrust_n, 1.5) / (std::sqrt(2 * kAirDensity * area) * config_.efficiency);
}

void BatteryModel::step(double dt, const std::vector<double>& thrusts) {
  double power = 0;
  for (double t : thrusts) power += motor_power(t);
  const double ocv = config_.cells * open_circuit_cell_voltage(soc_);
  const double r = config_.internal_resistance_ohm;
  // R I^2 - OCV I + P = 0, the smaller root (the load's operating point); past the pack's peak power
  // (OCV^2 / 4R) it delivers what it can.
  const double disc = ocv * ocv - 4 * r * power;
  const double motors_a = r > 0 ? (disc > 0 ? (ocv - std::sqrt(disc)) / (2 * r) : ocv / (2 * r)) : power / ocv;
  current_ = motors_a + config_.avionics_current_a;
  voltage_ = std::max(0.0, ocv - current_ * r);
  const double mah = current_ * dt / 3.6;  // A s -> mAh
  discharged_mah_ += mah;
  soc_ = std::max(0.0, soc_ - mah / config_.capacity_mah);
}

}  // namespace nnfc::sim
