// A simple flight-battery model for SITL telemetry (BATTERY_STATUS, SYS_STATUS): a LiPo pack of n cells in
// series with an open-circuit voltage that follows the state of charge (a typical LiPo discharge curve,
// table below), an internal resistance, and a current drawn by the motors' power plus the avionics.
//
//   motor power  P_i = T_i^1.5 / (sqrt(2 rho A) eta)  momentum theory for thrust T_i (N) of a propeller of
//                                                      disk area A, rho = 1.225 kg/m^3, eta = the overall
//                                                      efficiency (figure of merit x motor x ESC)
//   current      I   = P / V + I_avionics,  V = n OCV(soc) - I R   (solved for I: R I^2 - n OCV I + P = 0)
//   charge       d soc / dt = -I / capacity
//
// The defaults are an x500-class vehicle's: a 4S 5000 mAh pack, 10-inch propellers (0.254 m), eta 0.5,
// R = 15 mOhm for the pack, 0.5 A for the avionics: about 12 A in hover for the x500 (1.66 kg), 25 min to
// empty. It only reports: the flown dynamics do not depend on it (SitlOptions::thrust_sag is the
// robustness suite's separate model of a sagging thrust). Warnings as PX4's defaults: low at 15 %
// (BAT_LOW_THR), critical at 7 % (BAT_CRIT_THR), emergency at 5 % (BAT_EMERGEN_THR).
#pragma once
#include <vector>

namespace nnfc::sim {

struct BatteryConfig {
  int cells = 4;
  double capacity_mah = 5000;
  double internal_resistance_ohm = 0.015;  // the pack's
  double propeller_diameter_m = 0.254;
  double efficiency = 0.5;  // electrical power in -> ideal (momentum theory) rotor power out
  double avionics_current_a = 0.5;
  double initial_charge = 1.0;  // state of charge at start, 0..1
};

class BatteryModel {
 public:
  explicit BatteryModel(const BatteryConfig& config = {});
  // Draws for dt seconds with the motors producing `thrusts` (N each).
  void step(double dt, const std::vector<double>& thrusts);
  double charge() const { return soc_; }       // state of charge, 0..1
  double voltage() const { return voltage_; }  // V at the terminals, under the last load
  double current() const { return current_; }  // A
  double discharged_mah() const { return discharged_mah_; }
  double cell_voltage() const { return config_.cells > 0 ? voltage_ / config_.cells : 0; }  // balanced cells
  const BatteryConfig& config() const { return config_; }
  // A LiPo cell's open-circuit voltage at state of charge soc (0..1, clamped).
  static double open_circuit_cell_voltage(double soc);
  // The electrical power (W) one motor needs for thrust t (N), by the config's propeller and efficiency.
  double motor_power(double thrust_n) const;

 private:
  BatteryConfig config_;
  double soc_ = 1, voltage_ = 0, current_ = 0, discharged_mah_ = 0;
};

}  // namespace nnfc::sim
