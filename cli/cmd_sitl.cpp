// `nnfc sitl`: the vehicle in SITL until stopped (SIGINT) or for --duration, in real time or --speed
// times faster, speaking MAVLink 2 on UDP as PX4's SITL does: to a ground station at 127.0.0.1:14550 by
// default (QGroundControl listens there), --mavlink udp:HOST:PORT for another, answering from the port
// it sends from. The vehicle is the board's modules plus every registered controller (the neural mode
// among them), with the robot's parameter file: the parameters `nnfc params` lists. A policy uploaded by
// MAVLink FTP flies after MAV_CMD_USER_1 (modules/mavlink/link_policy.h); -o BASE logs the flight to
// BASE.ulg (or --ulog FILE, as `nnfc fly` names its outputs), with the SHA-256 and metadata of every policy
// the neural mode flew.
#ifdef NNFC_HAVE_MAVLINK_LINK
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "command.h"
#include "data_files.h"
#include "output_files.h"
#include "modules/logger/logger.h"
#include "modules/mavlink/link_policy.h"
#include "sim/robot_config.h"
#include "sitl/controllers.h"
#include "sitl/mavlink_udp.h"
#include "sitl/neural_controller.h"
#include "sitl/param_file.h"
#include "sitl/sitl.h"
#include "ulog/file_sink.h"

namespace nnfc::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_sigint(int) { g_stop = true; }

struct SitlArgs {
  std::string robot = data_file("configs/robots/x500.yaml");
  std::string params;
  std::string policy;
  std::string out;   // -o: BASE.ulg unless --ulog; "": none
  std::string ulog;  // "": none
  std::string mavlink = "udp:127.0.0.1:14550";
  int local_port = 0;
  std::string signing_key;  // "": unsigned (until a ground station sends SETUP_SIGNING)
  double duration = 0;      // s of simulated time; 0: until SIGINT
  double speed = 1;         // x real time; 0: as fast as the machine goes
  uint64_t seed = 1;
  bool quiet = false;
};

int run_sitl(const SitlArgs& a) {
  const sitl::UdpEndpoint remote = sitl::parse_udp_endpoint(a.mavlink);
  mavlink::LinkConfig link_config;
  link_config.signing_epoch = sitl::signing_timestamp_now();
  std::array<uint8_t, 32> key{};
  if (!a.signing_key.empty()) key = sitl::parse_signing_key(a.signing_key);
  const sim::RobotConfig robot = sim::load_robot_config(a.robot);
  sitl::SitlOptions opt;
  opt.seed = a.seed;
  sitl::Sitl sitl(robot, opt);
  std::vector<sitl::PreparedController> prepared;
  sitl::ControllerOptions copt;
  copt.policy = a.policy;
  for (const auto& c : sitl::controller_registry()) prepared.push_back(c.prepare(sitl, copt));
  const std::string file = a.params.empty() ? sitl::default_param_file(a.robot, robot.name) : a.params;
  if (!file.empty()) sitl::load_param_file(file, sitl.params(), &robot);

  std::unique_ptr<ulog::FileSink> sink;
  std::unique_ptr<logger::Logger> log;
  if (!a.ulog.empty()) {  // after the modules, so it logs their outputs of each step
    make_parent(a.ulog);
    sink = std::make_unique<ulog::FileSink>(a.ulog);
    log = std::make_unique<logger::Logger>(sitl.context(), *sink, "sitl");
    if (!log->init(logger::kSitlTopics)) throw std::runtime_error(a.ulog + ": " + log->error());
  }
  using Upload = mavlink::NeuralPolicyUpload<mavlink::kHostPolicyUploadBytes>;
  std::unique_ptr<Upload> upload;
  for (const auto& p : prepared) {
    if (p.flight_mode != "neural") continue;
    const auto neural = std::static_pointer_cast<neural_control::NeuralSitl>(p.resources);
    upload = std::make_unique<Upload>(*neural->module, log.get());
    if (log)
      Upload::log_policy(*log, *neural->module, neural->policy_data, neural->policy_size,
                         neural->policy_source.c_str());
  }

  sitl::UdpStream stream(remote, static_cast<uint16_t>(a.local_port));
  auto link = sitl::add_mavlink_link(sitl, stream, link_config);
  link->set_signing_key(key.data());
  if (upload) link->set_policy_target(upload.get());
  char pace[64], until[64];
  if (a.speed > 0)
    std::snprintf(pace, sizeof pace, "%gx real time", a.speed);
  else
    std::snprintf(pace, sizeof pace, "as fast as possible");
  if (a.duration > 0)
    std::snprintf(until, sizeof until, "for %g s", a.duration);
  else
    std::snprintf(until, sizeof until, "until Ctrl-C");
  std::fprintf(stderr, "nnfc sitl: %s, MAVLink sysid 1 from udp port %u to %s:%u, %s, %s\n", robot.name.c_str(),
               stream.local_port(), remote.host.c_str(), remote.port, pace, until);
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);

  using clk = std::chrono::steady_clock;
  const auto start = clk::now();
  double paced_until = 0;
  while (!g_stop && (a.duration <= 0 || sitl.time() < a.duration)) {
    sitl.step();
    // Pace every 2 ms of simulated time: sleep until the wall clock catches up with sim time / speed.
    if (a.speed > 0 && sitl.time() - paced_until >= 0.002) {
      paced_until = sitl.time();
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<clk::duration>(std::chrono::duration<double>(sitl.time() / a.speed)));
    }
  }
  const auto& s = link->stats();
  const auto& p = link->parser_stats();
  if (!a.quiet)
    std::fprintf(stderr,
                 "nnfc sitl: stopped at t = %.2f s; MAVLink out %u frames, in %u frames (%llu datagrams, %u CRC "
                 "errors, %u unknown ids, %u bytes dropped), %u commands, %u setpoints, %u refused unsigned\n",
                 sitl.time(), s.frames_out, s.frames_in, static_cast<unsigned long long>(stream.datagrams_in()),
                 p.crc_errors, p.unknown_ids, p.bytes_dropped, s.commands_in, s.setpoints_in, s.unsigned_refused);
  if (log) log->stop_triggers();
  return 0;
}

RegisterCommand reg{
    "sitl", "Fly the vehicle in SITL, speaking MAVLink on UDP (as PX4's SITL)", [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<SitlArgs>();
      sub.add_option("--robot", a->robot, "robot config")->capture_default_str();
      sub.add_option("--params", a->params, "parameter file (default configs/params/<robot>.yaml)");
      sub.add_option("--policy", a->policy, "neural mode's policy (.tflite; default: the compiled-in one)");
      sub.add_option("--mavlink", a->mavlink, "ground station to send to, udp:HOST:PORT")->capture_default_str();
      sub.add_option("--signing-key", a->signing_key,
                     "MAVLink 2 signing key, 64 hex digits: commands, parameter writes and uploads must be signed");
      sub.add_option("--mavlink-local-port", a->local_port, "local UDP port to send from (0: any free one)")
          ->check(CLI::Range(0, 65535));
      sub.add_option("--duration-s", a->duration, "simulated seconds to run (0: until Ctrl-C)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--speed", a->speed, "times real time (0: as fast as possible)")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("-o,--out", a->out, "base of the output file: BASE.ulg (overridden by --ulog; default none)");
      CLI::Option* ulog = sub.add_option(
          "--ulog", a->ulog, "ULog of the flight, with every policy the neural mode flew (default BASE.ulg)");
      sub.add_option("--seed", a->seed, "sensor noise and disturbance seed")->capture_default_str();
      sub.add_flag("--quiet", a->quiet, "no summary at the end");
      return [a, ulog]() {
        if (!ulog->count()) a->ulog = a->out.empty() ? "" : a->out + ".ulg";
        return run_sitl(*a);
      };
    }};

}  // namespace
}  // namespace nnfc::cli
#endif  // NNFC_HAVE_MAVLINK_LINK
