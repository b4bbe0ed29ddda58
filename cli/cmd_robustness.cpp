// `nnfc robustness`: the robustness suite. Flies each controller through the SITL square across harsher
// conditions than its config (noise x3, 30 ms estimate latency, motors 2x slower and faster, mass, thrust,
// inertia, wind gusts, battery sag) and seeds, and writes one table (Markdown and JSON) and one PNG.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "command.h"
#include "json_out.h"
#include "data_files.h"
#include "plot/figure.h"
#include "sitl/square_flight.h"
#include "square_run.h"

namespace nnfc::cli {
namespace {
namespace fs = std::filesystem;

struct Entry {
  std::string label, robot, controller, policy;
  std::vector<std::string> params = {};  // NAME=VALUE overrides for this entry's flights
};

struct Condition {
  std::string name, short_name;  // short_name: the figure's x axis
  std::function<void(sitl::SitlOptions&)> apply;
};

const std::vector<Condition>& conditions() {
  static const std::vector<Condition> c = {
      {"nominal", "nominal", [](sitl::SitlOptions&) {}},
      {"sensor noise x3", "noise x3", [](sitl::SitlOptions& o) { o.noise_scale = 3; }},
      {"estimate latency 30 ms", "30 ms", [](sitl::SitlOptions& o) { o.estimate_latency_ms = 30; }},
      {"motors 2x slower", "motors /2", [](sitl::SitlOptions& o) { o.vehicle_scales.motor_time_constant = 2; }},
      {"motors 2x faster", "motors x2", [](sitl::SitlOptions& o) { o.vehicle_scales.motor_time_constant = 0.5; }},
      {"mass x0.8", "m x0.8", [](sitl::SitlOptions& o) { o.vehicle_scales.mass = 0.8; }},
      {"mass x1.2", "m x1.2", [](sitl::SitlOptions& o) { o.vehicle_scales.mass = 1.2; }},
      {"thrust x0.85", "T x0.85", [](sitl::SitlOptions& o) { o.vehicle_scales.thrust_coefficient = 0.85; }},
      {"inertia x1.3", "J x1.3",
       [](sitl::SitlOptions& o) { o.vehicle_scales.inertia = Eigen::Vector3d::Constant(1.3); }},
      {"wind gusts 2 N (1 s)", "wind", [](sitl::SitlOptions& o) { o.wind_force_std = 2, o.wind_correlation_s = 1; }},
      {"battery sag -10%", "sag", [](sitl::SitlOptions& o) { o.thrust_sag = 0.1; }},
  };
  return c;
}

std::string num(double v, int prec = 4) {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

std::vector<Entry> default_entries() {
  const std::string x500 = data_file("configs/robots/x500.yaml");
  std::vector<Entry> e = {
      {"x500_ppo", x500, "neural", data_file("models/x500_ppo.tflite")},
      {"lmf_ppo", data_file("configs/robots/lmf.yaml"), "neural", data_file("models/lmf_ppo.tflite")},
  };
  // PX4's policy where the test data sits beside the source tree (a developer's checkout).
  const std::string px4 = std::string(NNFC_SOURCE_DIR) + "/../shared/testdata/tflite/px4_x500_e2e_15088.tflite";
  if (fs::exists(px4)) e.push_back({"PX4 Aerial Gym (x500)", x500, "neural", px4});
  e.push_back({"classical (x500)", x500, "classical", ""});
  return e;
}

Entry parse_entry(const std::string& s) {
  std::vector<std::string> f;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');) f.push_back(part);
  if (f.size() < 3 || f[0].empty())
    throw std::runtime_error("--entry '" + s +
                             "': expected LABEL,ROBOT.yaml,CONTROLLER[,POLICY.tflite][,NAME=VALUE...]");
  Entry e{f[0], f[1], f[2], "", {}};
  for (size_t i = 3; i < f.size(); ++i) {
    if (f[i].find('=') != std::string::npos)
      e.params.push_back(f[i]);
    else if (i == 3)
      e.policy = f[i];
    else
      throw std::runtime_error("--entry '" + s + "': '" + f[i] + "' after the policy is not a NAME=VALUE parameter");
  }
  return e;
}

struct Args {
  std::vector<std::string> entries;
  std::vector<std::uint64_t> seeds{1, 2, 3};
  std::string out = "runs/robustness";
  bool quiet = false;
  std::string figure_format = "png";  // of robustness.*
};

int run(const Args& a) {
  std::vector<Entry> entries;
  for (const auto& s : a.entries) entries.push_back(parse_entry(s));
  if (entries.empty()) entries = default_entries();
  if (a.seeds.empty()) throw std::runtime_error("--seeds: at least one seed");
  const auto& conds = conditions();
  std::vector<std::vector<sitl::SquareStats>> cells(entries.size(), std::vector<sitl::SquareStats>(conds.size()));
  const int total = static_cast<int>(entries.size() * conds.size() * a.seeds.size());
  const bool tty = isatty(fileno(stderr));
  int done = 0;
  for (size_t e = 0; e < entries.size(); ++e) {
    for (size_t c = 0; c < conds.size(); ++c) {
      std::vector<sitl::SquareSummary> flights;
      for (std::uint64_t seed : a.seeds) {
        SquareRunSpec spec;
        spec.robot = entries[e].robot;
        spec.controller = entries[e].controller;
        spec.policy = entries[e].policy;
        spec.param_overrides = entries[e].params;
        spec.options.seed = seed;
        conds[c].apply(spec.options);
        SquareRun run = prepare_square_run(spec);
        sitl::SquareFlightOptions fo;
        fo.flight_mode = run.prepared.flight_mode;
        const sitl::SquareFlight flight = sitl::fly_square(*run.sitl, fo);
        flights.push_back(flight.summary);
        if (!a.quiet) {
          ++done;
          if (tty)  // redrawn in place
            std::fprintf(stderr, "\r[%3d/%3d] %-24s %-24s seed %llu   ", done, total, entries[e].label.c_str(),
                         conds[c].name.c_str(), static_cast<unsigned long long>(seed));
          else if (done * 10 / total != (done - 1) * 10 / total)  // a log: a line per 10%
            std::fprintf(stderr, "nnfc robustness: %3d%% (%d/%d flights) %s, %s\n", done * 100 / total, done, total,
                         entries[e].label.c_str(), conds[c].name.c_str());
        }
      }
      cells[e][c] = sitl::square_stats(flights);
    }
  }
  if (!a.quiet && tty) std::fprintf(stderr, "\n");

  fs::create_directories(a.out);
  std::string seeds;
  for (auto s : a.seeds) seeds += (seeds.empty() ? "" : ",") + std::to_string(s);
  std::ofstream md(fs::path(a.out) / "robustness.md");
  md << "Square mission in SITL, seeds " << seeds << " (mean over the seeds whose flight finished, n/a where none did; "
     << "overshoot and worst hold std: the worst such seed; failsafes, crashes and failed flights: over all seeds). "
     << "Hold std: motor-command std over the last 2 s of each segment; |du|: mean change per control step; "
     << "Sm: CAPS spectral smoothness; sat %: control steps with a motor command below 0.05 or above 0.95; "
     << "max du: the largest one-step change of any motor command (worst seed).\n\n";
  md << "| condition | controller | RMSE m | max overshoot m | hover error m | hold std | worst hold std | mean abs du "
        "| Sm | sat % | max du | failsafes | crashes | failed |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  Json rows = Json::array();
  for (size_t c = 0; c < conds.size(); ++c)
    for (size_t e = 0; e < entries.size(); ++e) {
      const sitl::SquareStats& x = cells[e][c];
      md << "| " << conds[c].name << " | " << entries[e].label << " | " << num(x.rmse, 3) << " | "
         << num(x.overshoot, 3) << " | " << num(x.hover, 3) << " | " << num(x.hold_std) << " | "
         << num(x.hold_std_worst) << " | " << num(x.change) << " | " << num(x.smooth) << " | "
         << num(100 * x.saturated, 2) << " | " << num(x.max_change, 3) << " | " << x.failsafes << " | " << x.crashes
         << " | " << x.failed << "/" << x.flights << (x.failed ? " (" + x.failure + ")" : "") << " |\n";
      rows.push_back({{"condition", conds[c].name},
                      {"controller", entries[e].label},
                      {"flights", x.flights},
                      {"rmse_m", json_num(x.rmse, 5)},
                      {"max_overshoot_m", json_num(x.overshoot, 5)},
                      {"hover_error_m", json_num(x.hover, 5)},
                      {"hold_std", json_num(x.hold_std, 5)},
                      {"hold_std_worst", json_num(x.hold_std_worst, 5)},
                      {"mean_abs_change", json_num(x.change, 5)},
                      {"smoothness", json_num(x.smooth, 5)},
                      {"saturated_fraction", json_num(x.saturated, 5)},
                      {"max_abs_change", json_num(x.max_change, 5)},
                      {"failsafes", x.failsafes},
                      {"crashes", x.crashes},
                      {"failed", x.failed},
                      {"failure", x.failed ? Json(x.failure) : Json()}});
    }
  {
    std::ofstream js(fs::path(a.out) / "robustness.json");
    js << Json{{"seeds", a.seeds}, {"rows", rows}}.dump(-1, ' ', false, Json::error_handler_t::replace) << "\n";
    if (!js) throw std::runtime_error((fs::path(a.out) / "robustness.json").string() + ": cannot write");
  }

  plot::Figure fig;
  fig.title = "nnfc robustness: the SITL square per condition (robustness.md)";
  fig.xlabel = "condition";
  for (size_t c = 0; c < conds.size(); ++c) fig.xticks.push_back({static_cast<double>(c), conds[c].short_name});
  fig.xlim = std::make_pair(-0.4, static_cast<double>(conds.size()) - 0.6);
  auto metric = [&](const std::string& title, const std::string& ylabel, auto get) {
    auto& ax = fig.add_axes(title, ylabel);
    for (size_t e = 0; e < entries.size(); ++e) {
      std::vector<double> x, y;
      for (size_t c = 0; c < conds.size(); ++c) {
        x.push_back(static_cast<double>(c));
        y.push_back(get(cells[e][c]));
      }
      ax.add_series(entries[e].label, x, y).markers = true;
    }
  };
  metric("square RMSE", "RMSE [m]", [](const sitl::SquareStats& c) { return c.rmse; });
  metric("max overshoot", "overshoot [m]", [](const sitl::SquareStats& c) { return c.overshoot; });
  metric("motor-command std while holding (mean over seeds)", "std [0..1]",
         [](const sitl::SquareStats& c) { return c.hold_std; });
  metric("failsafes + crashes", "count", [](const sitl::SquareStats& c) { return double(c.failsafes + c.crashes); });
  fig.save((fs::path(a.out) / ("robustness." + a.figure_format)).string());

  std::ifstream in(fs::path(a.out) / "robustness.md");
  std::printf("%s", std::string(std::istreambuf_iterator<char>(in), {}).c_str());
  std::fprintf(stderr, "nnfc robustness: wrote %s/robustness.{md,json,%s}\n", a.out.c_str(), a.figure_format.c_str());
  int bad = 0;
  for (const auto& row : cells)
    for (const auto& x : row) bad += x.failed;
  return bad ? 2 : 0;
}

RegisterCommand reg{
    "robustness", "Fly controllers through the SITL square across harsher conditions; one table and one figure",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<Args>();
      sub.add_option("--entry", a->entries,
                     "LABEL,ROBOT.yaml,CONTROLLER[,POLICY.tflite][,NAME=VALUE...] (repeatable; parameters override the "
                     "entry's; default: the shipped policies, PX4's policy where ../shared has it, the cascade)");
      sub.add_option("--seeds", a->seeds, "sensor-noise seeds")->delimiter(',')->capture_default_str();
      sub.add_option("-o,--out", a->out, "output folder (robustness.md, .json and the figure)")->capture_default_str();
      sub.add_option("--figure-format", a->figure_format, "format of the figure robustness.*")
          ->capture_default_str()
          ->check(CLI::IsMember({"png", "svg", "pdf"}));
      sub.add_flag("--quiet", a->quiet, "no progress line");
      return [a] { return run(*a); };
    }};

}  // namespace
}  // namespace nnfc::cli
