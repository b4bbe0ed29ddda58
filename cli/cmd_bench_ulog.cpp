// `nnfc bench ulog [--json]`: cost of logging on the host, each against a plain baseline in the same run:
// the writer's data() per message against a memcpy of the same bytes into the same buffer, the logger
// module's run() per control step (seven topics), the reader's throughput on a real PX4 log, and the
// time to render the flight figure.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "json_out.h"
#include "boards/sitl/sitl_board.h"
#include "modules/logger/logger.h"
#include "plot/flight_figure.h"
#include "ulog/ulog_reader.h"

namespace nnfc::cli {
namespace {

using clk = std::chrono::steady_clock;

template <class F>
double ns_per_call(F&& f, double seconds) {
  for (int i = 0; i < 1000; ++i) f();  // warm-up
  long n = 0;
  const auto t0 = clk::now();
  double el = 0;
  long chunk = 1000;
  while (el < seconds) {
    for (long i = 0; i < chunk; ++i) f();
    n += chunk;
    el = std::chrono::duration<double>(clk::now() - t0).count();
    if (el < seconds / 20) chunk *= 2;
  }
  return el * 1e9 / static_cast<double>(n);
}

struct Options {
  double seconds = 0.5;
  std::string log = std::string(NNFC_SOURCE_DIR) + "/../shared/testdata/ulog/sample.ulg";
  bool json = false;
};

RegisterBench reg{
    "ulog", "ULog writer, logger module, reader and flight figure timings", [](CLI::App& sub) -> RunFn {
      auto o = std::make_shared<Options>();
      sub.add_option("--time-s", o->seconds, "Minimum time per measurement")->check(positive_number());
      sub.add_option("--log", o->log, "ULog file for the reader measurement")->check(CLI::ExistingFile);
      sub.add_flag("--json", o->json, "Print JSON");
      return [o]() {
        // PX4's sample log where ../shared/testdata is beside the tree; else nnfc fly's own log.
        if (!std::filesystem::exists(o->log)) {
          if (!std::filesystem::exists("runs/fly.ulg"))
            throw std::runtime_error(o->log + " not found: pass --log FILE.ulg (nnfc fly writes runs/fly.ulg)");
          o->log = "runs/fly.ulg";
        }
        static uint8_t buf[1 << 20];
        // Writer: one vehicle_angular_velocity per call, into a RAM buffer that is reset when full.
        logger::BufferSink sink(buf, sizeof buf);
        logger::UlogWriter w(sink);
        const auto& fmt = core::format_of<msg::vehicle_angular_velocity_s>();
        w.header(0);
        w.format(fmt);
        w.add_logged(fmt, 0);
        msg::vehicle_angular_velocity_s av{};
        const size_t header_bytes = sink.size();
        const double writer_ns = ns_per_call(
            [&] {
              ++av.timestamp;
              if (w.data(0, &av) != logger::WriteStatus::Ok) {
                sink.clear();
                w.data(0, &av);
              }
            },
            o->seconds);
        size_t pos = header_bytes;
        const size_t msg_bytes = 3 + 2 + logger::logged_size(fmt);
        const double memcpy_ns = ns_per_call(
            [&] {
              ++av.timestamp;
              if (pos + msg_bytes > sizeof buf) pos = 0;
              std::memcpy(buf + pos + 5, &av, msg_bytes - 5);
              pos += msg_bytes;
            },
            o->seconds);

        // Logger module: one control step = publish 6 topics and run the queue, on a board with the logger
        // and on one without (the baseline: the same publishes, nothing listening).
        using Board = boards::BareBoard;
        auto with = std::make_unique<Board>(), without = std::make_unique<Board>();
        logger::BufferSink lsink(buf, sizeof buf);
        logger::Logger lg(with->ctx, lsink, "bench");
        if (!lg.init()) throw std::runtime_error(lg.error());
        msg::vehicle_attitude_s att{};
        msg::vehicle_local_position_s lp{};
        msg::trajectory_setpoint_s sp{};
        msg::actuator_motors_s am{};
        msg::neural_control_s nc{};
        auto step = [&](Board& b) {
          b.clock.advance_us(1538);  // 650 Hz
          const uint64_t t = b.clock.now_us();
          av.timestamp = att.timestamp = lp.timestamp = sp.timestamp = am.timestamp = nc.timestamp = t;
          b.topics.vehicle_angular_velocity.publish(av);
          b.topics.vehicle_attitude.publish(att);
          b.topics.vehicle_local_position.publish(lp);
          b.topics.trajectory_setpoint.publish(sp);
          b.topics.neural_control.publish(nc);
          b.topics.actuator_motors.publish(am);
          b.queue.run_pending();
        };
        const double step_ns = ns_per_call(
            [&] {
              step(*with);
              if (lsink.size() > sizeof buf - 4096) lsink.clear();
            },
            o->seconds);
        const double bare_step_ns = ns_per_call([&] { step(*without); }, o->seconds);

        // Reader and figure.
        double read_s = 1e9;  // best of five: the first read also pays for page faults
        for (int r = 0; r < 5; ++r) {
          const auto t = clk::now();
          const ulog::Log l = ulog::Log::read_file(o->log);
          read_s = std::min(read_s, std::chrono::duration<double>(clk::now() - t).count());
        }
        const ulog::Log log = ulog::Log::read_file(o->log);
        auto t0 = clk::now();
        std::FILE* f = std::fopen(o->log.c_str(), "rb");
        std::fseek(f, 0, SEEK_END);
        const double mb = static_cast<double>(std::ftell(f)) / 1e6;
        std::fclose(f);
        t0 = clk::now();
        const plot::Image img = plot::flight_figure({{"bench", &log}}).render();
        const double fig_s = std::chrono::duration<double>(clk::now() - t0).count();

        if (o->json) {
          print_json({{"writer_data_ns", json_num(writer_ns, 1)},
                      {"memcpy_same_bytes_ns", json_num(memcpy_ns, 1)},
                      {"writer_over_memcpy", json_num(writer_ns / memcpy_ns, 2)},
                      {"message_bytes", msg_bytes},
                      {"step_with_logger_ns", json_num(step_ns, 1)},
                      {"step_without_logger_ns", json_num(bare_step_ns, 1)},
                      {"reader_mb_per_s", json_num(mb / read_s, 1)},
                      {"figure_ms", json_num(fig_s * 1e3, 1)},
                      {"figure_pixels", img.width * img.height}});
        } else {
          std::printf("writer data(): %.1f ns per %zu-byte message (memcpy of the same bytes: %.1f ns, ratio %.2f)\n",
                      writer_ns, msg_bytes, memcpy_ns, writer_ns / memcpy_ns);
          std::printf("control step, 6 topics published: %.0f ns with the logger, %.0f ns without\n", step_ns,
                      bare_step_ns);
          std::printf("reader: %.1f MB/s (%s, %.1f MB, %zu data messages)\n", mb / read_s, o->log.c_str(), mb,
                      log.data_message_count());
          std::printf("flight figure: %.1f ms (%dx%d)\n", fig_s * 1e3, img.width, img.height);
        }
        return 0;
      };
    }};

}  // namespace
}  // namespace nnfc::cli
