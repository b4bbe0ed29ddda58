// `nnfc sysid LOG.ulg --mass KG [--robot BASE.yaml] --out NEW.yaml`: identifies the vehicle that flew a
// PX4 ULog (nnfc's SITL or PX4's own), writes the robot config the simulator needs to behave like it
// (the base file's geometry kept), prints each value with its uncertainty and what could not be
// identified, and draws logged against simulated responses (the simulator on the logged commands).
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.h"
#include "data_files.h"
#include "output_files.h"
#include "plot/figure.h"
#include "sim/robot_config.h"
#include "sysid/flight_data.h"
#include "sysid/identify.h"
#include "sysid/replay.h"
#include "sysid/robot_yaml.h"
#include "ulog/ulog_reader.h"

namespace nnfc::cli {
namespace {

struct SysidArgs {
  std::string log;
  double mass = 0;
  std::string robot = data_file("configs/robots/x500.yaml");
  std::string out;
  std::string figure;  // "" : beside --out, .png; else .png, .svg or .pdf
  std::vector<int> channels;
  int bootstrap = 200;
  double cutoff_hz = 0;
  double window_s = 0.5;
  double trim_s = 0.5, min_segment_s = 1.0, min_airborne_s = 2.0;
  uint64_t seed = 1;
};

std::string value_text(double v, const std::string& unit) {
  char b[64];
  std::snprintf(b, sizeof b, "%.5g%s%s", v, unit.empty() ? "" : " ", unit.c_str());
  return b;
}

int run_sysid(const SysidArgs& a) {
  if (!(a.mass > 0) || !std::isfinite(a.mass))
    throw std::runtime_error(a.log + ": --mass must be the vehicle's weighed mass in kg, > 0 (got " +
                             std::to_string(a.mass) + ")");
  const sim::RobotConfig base = sim::load_robot_config(a.robot);
  std::vector<int> channels;
  for (int c : a.channels) channels.push_back(c - 1);  // the user counts from 1, as PX4's MAIN outputs
  const ulog::Log log = ulog::Log::read_file(a.log);
  sysid::FlightDataOptions fo;
  fo.motors = static_cast<int>(base.motors.size());
  fo.channels = channels;
  fo.trim_s = a.trim_s;
  fo.min_segment_s = a.min_segment_s;
  const sysid::FlightData data = sysid::load_flight(log, a.log, fo);
  sysid::SysidOptions so;
  so.mass = a.mass;
  so.bootstrap = a.bootstrap;
  so.cutoff_hz = a.cutoff_hz;
  so.seed = a.seed;
  so.min_airborne_s = a.min_airborne_s;
  const std::clock_t c0 = std::clock();
  const sysid::SysidResult r = sysid::identify(data, base, so);
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

  std::printf(
      "nnfc sysid: %s, %.1f s airborne (%d bootstrap blocks of 0.5 s), fits low-passed at %.0f Hz, base %s, mass %.4g "
      "kg\n",
      a.log.c_str(), r.airborne_s, r.blocks, r.cutoff_hz, a.robot.c_str(), a.mass);
  for (const auto& s : r.sources) std::printf("  %s\n", s.c_str());
  std::printf("  %-34s %-16s %-14s %s\n", "parameter", "value", "+- 1 sigma", "base");
  for (const auto& e : r.estimates) {
    std::string unc = e.identified ? value_text(e.std, "") : "not identified";
    std::printf("  %-34s %-16s %-14s %s\n", e.key.c_str(), value_text(e.value, e.unit).c_str(), unc.c_str(),
                value_text(e.base, "").c_str());
  }
  std::printf("  notes:\n");
  for (const auto& e : r.estimates)
    if (!e.note.empty()) std::printf("    %s: %s\n", e.key.c_str(), e.note.c_str());

  // The fit: the simulator on the logged commands, reset to the log every window.
  const sysid::Replay rid = sysid::replay(data, r.robot, a.window_s, r.cutoff_hz);
  sim::RobotConfig base_weighed = base;
  base_weighed.mass = a.mass;
  const sysid::Replay rb = sysid::replay(data, base_weighed, a.window_s, r.cutoff_hz);
  std::printf("  fit (simulator on the logged motor commands, reset to the log every %.2f s):\n", a.window_s);
  std::printf("    body rate RMS error p q r: identified %.4f %.4f %.4f rad/s, base %.4f %.4f %.4f rad/s\n",
              rid.rate_rms.x(), rid.rate_rms.y(), rid.rate_rms.z(), rb.rate_rms.x(), rb.rate_rms.y(), rb.rate_rms.z());
  std::printf(
      "    vertical specific force RMS error: identified %.4f m/s^2, base %.4f m/s^2 (both at the weighed mass)\n",
      rid.fz_rms, rb.fz_rms);
  std::printf("  identification took %.2f s of CPU\n", cpu_s);

  std::vector<std::string> header = {
      "Identified by `nnfc sysid` from " + std::filesystem::path(a.log).filename().string() + " (mass " +
          value_text(a.mass, "kg") + " as weighed); geometry, sensors and contact from " +
          std::filesystem::path(a.robot).filename().string() + ".",
  };
  for (const auto& e : r.estimates)
    header.push_back(
        e.key + ": " +
        (e.identified ? value_text(e.value, e.unit) + " +- " + value_text(e.std, "") : "base value, not identified") +
        (e.note.empty() ? "" : " (" + e.note + ")"));
  char fit[200];
  std::snprintf(fit, sizeof fit,
                "fit: body rate RMS %.4f %.4f %.4f rad/s, vertical specific force RMS %.4f m/s^2 (resets every %.2f s)",
                rid.rate_rms.x(), rid.rate_rms.y(), rid.rate_rms.z(), rid.fz_rms, a.window_s);
  header.push_back(fit);
  make_parent(a.out);
  sysid::write_robot_yaml(r.robot, header, a.out);
  sim::load_robot_config(a.out);  // what we wrote must load
  const std::string fig_path =
      a.figure.empty() ? std::filesystem::path(a.out).replace_extension(".png").string() : a.figure;
  make_parent(fig_path);
  sysid::replay_figure("sysid " + std::filesystem::path(a.log).filename().string() +
                           ": logged vs simulated on the logged motor commands",
                       rid, rb, 10.0)
      .save(fig_path);
  std::printf("wrote %s and %s\n", a.out.c_str(), fig_path.c_str());
  return 0;
}

RegisterCommand reg{
    "sysid", "Identify a vehicle from a flight log (.ulg) and write its robot config", [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<SysidArgs>();
      sub.add_option("log", a->log, "flight log (PX4 ULog: nnfc SITL or PX4)")->required()->check(CLI::ExistingFile);
      sub.add_option("--mass", a->mass, "the vehicle's mass as weighed, kg")->required();
      sub.add_option("--robot", a->robot,
                     "base robot config: geometry, sensors, and the values kept where the log says nothing")
          ->capture_default_str();
      sub.add_option("--out,-o", a->out, "robot config to write (.yaml)")->required();
      sub.add_option("--figure", a->figure,
                     "logged vs simulated responses: .png, .svg or .pdf (default: --out with .png)")
          ->check(CLI::Validator(
              [](std::string& p) { return p.empty() ? std::string() : plot::figure_format_error(p); }, "FIGURE"));
      sub.add_option("--motor-channels", a->channels,
                     "output channels of the motors, from 1, in the robot's motor order "
                     "(default 1..N; e.g. 5,6,7,8 for a VTOL's lift motors)")
          ->delimiter(',');
      sub.add_option("--bootstrap", a->bootstrap, "bootstrap replicates for the uncertainties")
          ->capture_default_str()
          ->check(CLI::Range(0, 10000));
      sub.add_option("--cutoff-hz", a->cutoff_hz, "low-pass of the fits (default: min(30 Hz, 0.15 x the gyro rate))")
          ->check(CLI::Range(0.0, 1000.0));
      sub.add_option("--window-s", a->window_s, "replay: reset the simulator to the log this often, s")
          ->capture_default_str()
          ->check(CLI::Range(0.01, 100.0));
      sub.add_option("--seed", a->seed, "bootstrap seed")->capture_default_str();
      sub.add_option("--trim-s", a->trim_s, "dropped at each end of an airborne stretch (take-off, landing), s")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 60.0));
      sub.add_option("--min-segment-s", a->min_segment_s, "shorter airborne stretches are not used, s")
          ->capture_default_str()
          ->check(CLI::Range(0.05, 3600.0));
      sub.add_option("--min-airborne-s", a->min_airborne_s, "less airborne time in all is refused, s")
          ->capture_default_str()
          ->check(CLI::Range(0.1, 3600.0));
      return [a]() { return run_sysid(*a); };
    }};

}  // namespace
}  // namespace nnfc::cli
