// `nnfc fly` writes the flight's ULog (the logger module on the SITL board) and the paper-like figure
// made from that log: --ulog FILE, --figure FILE ("" for none). An add-on of the fly command.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "modules/logger/logger.h"
#include "plot/flight_figure.h"
#include "sitl/controllers.h"
#include "sitl/sitl.h"
#include "sitl/square_flight.h"
#include "ulog/file_sink.h"
#include "ulog/ulog_reader.h"

namespace nnfc::cli {
namespace {

struct FlyLog {
  std::string ulog = "runs/fly.ulg";
  std::string figure = "runs/fly.png";
  std::unique_ptr<ulog::FileSink> sink;
  std::unique_ptr<logger::Logger> logger;
};

FlyLog& state() {
  static FlyLog s;
  return s;
}

void make_parent(const std::string& path) {
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
}

sitl::RegisterFlyAddon reg{{
    "ulog",
    [](CLI::App& sub) {
      sub.add_option("--ulog", state().ulog, "ULog of the flight (\"\" for none)")->capture_default_str();
      sub.add_option("--figure", state().figure, "figure of the flight, from its ULog: .png, .svg or .pdf (\"\" for none)")
          ->capture_default_str()
          ->check(CLI::Validator([](std::string& p) { return p.empty() ? std::string() : plot::figure_format_error(p); }, "FIGURE"));
    },
    [](sitl::Sitl& sitl) {
      FlyLog& s = state();
      if (s.ulog.empty()) return;
      make_parent(s.ulog);
      s.sink = std::make_unique<ulog::FileSink>(s.ulog);
      // Constructed after the board's modules, so it runs after them in each step and logs their outputs.
      s.logger = std::make_unique<logger::Logger>(sitl.context(), *s.sink, "sitl");
      if (!s.logger->init(logger::kSitlTopics)) throw std::runtime_error(s.ulog + ": " + s.logger->error());
    },
    [](sitl::Sitl&, const sitl::SquareFlight& flight) {
      FlyLog& s = state();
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
      if (s.figure.empty()) return;
      const ulog::Log log = ulog::Log::read_file(s.ulog);
      make_parent(s.figure);
      const auto& q = flight.summary.actuation;
      char note[160];
      std::snprintf(note, sizeof note, "square: hold std %.4f, mean |du| %.4f, Sm %.4f (%.0f Hz)", q.hold_std,
                    q.mean_abs_change, q.smoothness, q.rate_hz);
      plot::flight_figure({{std::filesystem::path(s.ulog).stem().string(), &log}}, note).save(s.figure);
      std::fprintf(stderr, "nnfc fly: wrote %s and %s\n", s.ulog.c_str(), s.figure.c_str());  // stdout stays the summary (--json)
    },
}};

}  // namespace
}  // namespace nnfc::cli
