// `nnfc fly` writes the flight's ULog (the logger module on the SITL board) and the paper-like figure
// made from that log: --ulog FILE, --figure FILE ("" for none). An add-on of the fly command.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "modules/logger/logger.h"
#include "output_files.h"
#include "plot/flight_figure.h"
#include "sitl/controllers.h"
#include "sitl/sitl.h"
#include "sitl/square_flight.h"
#include "ulog/file_sink.h"
#include "ulog/ulog_reader.h"

namespace nnfc::cli {
namespace {

struct FlyLog {
  std::string ulog, figure;  // "": none; by default fly's -o BASE: BASE.ulg, BASE.png
  CLI::Option *ulog_option = nullptr, *figure_option = nullptr, *out_option = nullptr;
  std::unique_ptr<ulog::FileSink> sink;
  std::unique_ptr<logger::Logger> logger;
};

FlyLog& state() {
  static FlyLog s;
  return s;
}

void write_figure(const FlyLog& s, const sitl::SquareFlight& flight) {
  if (s.figure.empty()) return;
  const ulog::Log log = ulog::Log::read_file(s.ulog);
  make_parent(s.figure);
  const auto& q = flight.summary.actuation;
  auto f = [](double v, int d) {
    if (!std::isfinite(v)) return std::string("n/a");
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", d, v);
    return std::string(b);
  };
  const std::string note = !flight.summary.scored
                               ? "not scored: " + flight.summary.failure
                               : "square: hold std " + f(q.hold_std, 4) + ", mean |du| " + f(q.mean_abs_change, 4) +
                                     ", Sm " + f(q.smoothness, 4) + " (" + f(q.rate_hz, 0) + " Hz)";
  plot::flight_figure({{std::filesystem::path(s.ulog).stem().string(), &log}}, note).save(s.figure);
  std::fprintf(stderr, "nnfc fly: wrote %s and %s\n", s.ulog.c_str(),
               s.figure.c_str());  // stdout stays the summary (--json)
}

sitl::RegisterFlyAddon reg{{
    "ulog",
    [](CLI::App& sub) {
      FlyLog& s = state();
      s.ulog_option = sub.add_option("--ulog", s.ulog, "ULog of the flight (default BASE.ulg; \"\" for none)");
      s.figure_option =
          sub.add_option("--figure", s.figure,
                         "figure of the flight, from its ULog: .png, .svg or .pdf (default BASE.png; \"\" for none)")
              ->check(CLI::Validator(
                  [](std::string& p) { return p.empty() ? std::string() : plot::figure_format_error(p); }, "FIGURE"));
      s.out_option = sub.get_option_no_throw("--out");
    },
    [](sitl::Sitl& sitl) {
      FlyLog& s = state();
      const std::string base = s.out_option ? s.out_option->as<std::string>() : std::string("runs/fly");
      if (!s.ulog_option->count()) s.ulog = base.empty() ? "" : base + ".ulg";
      if (!s.figure_option->count()) s.figure = base.empty() || s.ulog.empty() ? "" : base + ".png";
      if (s.ulog.empty()) return;
      make_parent(s.ulog);
      if (sitl.remote()) {  // hardware in the loop: the image's own log
        sitl.remote()->set_log_file(s.ulog);
        return;
      }
      s.sink = std::make_unique<ulog::FileSink>(s.ulog);
      // Constructed after the board's modules, so it runs after them in each step and logs their outputs.
      s.logger = std::make_unique<logger::Logger>(sitl.context(), *s.sink, "sitl");
      if (!s.logger->init(logger::kSitlTopics)) throw std::runtime_error(s.ulog + ": " + s.logger->error());
    },
    [](sitl::Sitl& sitl, const sitl::SquareFlight& flight) {
      FlyLog& s = state();
      if (sitl.remote() && !s.ulog.empty()) return write_figure(s, flight);
      if (!s.logger) return;
      s.logger->log_string(flight.summary.completed ? logger::LogLevel::Info : logger::LogLevel::Error,
                           flight.summary.completed ? "[fly] square completed" : "[fly] square failed");
      s.logger->stop_triggers();
      if (s.logger->dropped() != 0 || s.logger->lost() != 0)
        std::fprintf(stderr, "nnfc fly: the log lost %u messages (sink) and %u publications\n", s.logger->dropped(),
                     s.logger->lost());
      s.logger.reset();
      s.sink->close();
      s.sink.reset();
      write_figure(s, flight);
    },
}};

}  // namespace
}  // namespace nnfc::cli
