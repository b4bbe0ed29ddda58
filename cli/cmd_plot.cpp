// `nnfc plot A.ulg [B.ulg ...] [--out fig.png|.svg|.pdf]`: the flight figure of one log, or several overlaid
// (x, y, z against setpoints, velocities, motor commands; neural-mode intervals shaded).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.h"
#include "plot/flight_figure.h"
#include "ulog/ulog_reader.h"

namespace nnfc::cli {
namespace {

struct PlotOptions {
  std::vector<std::string> logs;
  std::vector<std::string> labels;
  std::string out = "fig.png";
  int width = 1400;
};

RegisterCommand reg{
    "plot", "Figure of one or more flight logs (.ulg) overlaid, as PNG, SVG or PDF", [](CLI::App& sub) -> RunFn {
      auto o = std::make_shared<PlotOptions>();
      sub.add_option("logs", o->logs, "ULog files (one figure, flights overlaid)")
          ->required()
          ->check(CLI::ExistingFile);
      sub.add_option("--out,-o", o->out, "figure to write: .png, .svg or .pdf")
          ->capture_default_str()
          ->check(CLI::Validator([](std::string& p) { return plot::figure_format_error(p); }, "FIGURE"));
      sub.add_option("--labels", o->labels, "legend label per log (default: file names)")->delimiter(',');
      sub.add_option("--width", o->width, "figure width in pixels (points in SVG and PDF)")
          ->capture_default_str()
          ->check(CLI::Range(400, 8000));
      return [o]() {
        if (!o->labels.empty() && o->labels.size() != o->logs.size())
          throw std::runtime_error("--labels: " + std::to_string(o->labels.size()) + " labels for " +
                                   std::to_string(o->logs.size()) + " logs");
        std::vector<ulog::Log> logs;
        logs.reserve(o->logs.size());
        for (const auto& path : o->logs) logs.push_back(ulog::Log::read_file(path));
        std::vector<plot::FlightLog> flights;
        for (size_t i = 0; i < logs.size(); ++i)
          flights.push_back(
              {o->labels.empty() ? std::filesystem::path(o->logs[i]).stem().string() : o->labels[i], &logs[i]});
        plot::Figure fig = plot::flight_figure(flights);
        fig.width = o->width;
        fig.save(o->out);
        std::printf("wrote %s\n", o->out.c_str());
        return 0;
      };
    }};

}  // namespace
}  // namespace nnfc::cli
