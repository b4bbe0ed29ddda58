// `nnfc sitl`: the vehicle in SITL until stopped (SIGINT) or for --duration, in real time or --speed
// times faster, speaking MAVLink 2 on UDP as PX4's SITL does, on two links by default: the ground
// station's to 127.0.0.1:14550 from port 18570 (QGroundControl listens there) and the API/offboard link to
// 127.0.0.1:14540 from port 14580 (MAVSDK's and MAVROS's default, PX4's onboard stream rates). --mavlink
// udp:HOST:PORT[,local=PORT][,mode=normal|onboard], repeatable, names the links instead; --no-api-link
// keeps only the ground station's. Each link answers from the port it sends from, to whoever asked;
// the links share one vehicle (link.h). The vehicle is the board's modules plus every registered controller (the neural
// mode among them), with the robot's parameter file: the parameters `nnfc params` lists. A policy uploaded by MAVLink
// FTP flies after MAV_CMD_USER_1 (modules/mavlink/link_policy.h); -o BASE logs the flight to BASE.ulg (or --ulog FILE,
// as `nnfc fly` names its outputs), with the SHA-256 and metadata of every policy the neural mode flew.
#ifdef NNFC_HAVE_MAVLINK_LINK
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>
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
  std::string out;                   // -o: BASE.ulg unless --ulog; "": none
  std::string ulog;                  // "": none
  std::vector<std::string> mavlink;  // empty: sitl::kDefaultLinks
  bool no_api_link = false;
  int local_port = -1;      // the first link's local port where its spec has none (-1: the spec's, else any)
  std::string signing_key;  // "": unsigned (until a ground station sends SETUP_SIGNING)
  double duration = 0;      // s of simulated time; 0: until SIGINT
  double speed = 1;         // x real time; 0: as fast as the machine goes
  uint64_t seed = 1;
  bool quiet = false;
};

int run_sitl(const SitlArgs& a) {
  std::vector<sitl::UdpLinkSpec> specs;
  if (a.mavlink.empty()) {
    for (const char* d : sitl::kDefaultLinks) specs.push_back(sitl::parse_udp_link(d));
    if (a.no_api_link) specs.pop_back();
  } else {
    if (a.no_api_link) throw std::invalid_argument("--no-api-link: with --mavlink the links are the ones it names");
    for (const auto& m : a.mavlink) specs.push_back(sitl::parse_udp_link(m));
  }
  if (specs.size() > static_cast<size_t>(mavlink::Link::kMaxInstances))
    throw std::invalid_argument("--mavlink: at most " + std::to_string(mavlink::Link::kMaxInstances) + " links");
  if (a.local_port >= 0) specs[0].local_port = a.local_port;
  const uint64_t signing_epoch = sitl::signing_timestamp_now();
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

  // One Link per UDP socket, one vehicle (link.h): each its own sequence numbers, streams and FTP session.
  std::vector<std::unique_ptr<sitl::UdpStream>> streams;
  std::vector<std::unique_ptr<mavlink::Link>> links;
  for (size_t i = 0; i < specs.size(); ++i) {
    const sitl::UdpLinkSpec& spec = specs[i];
    try {
      streams.push_back(std::make_unique<sitl::UdpStream>(
          spec.remote, static_cast<uint16_t>(spec.local_port < 0 ? 0 : spec.local_port)));
    } catch (const std::runtime_error& e) {
      if (spec.local_port <= 0) throw;
      throw std::runtime_error(std::string(e.what()) +
                               " (another SITL on this port? --mavlink udp:" + spec.remote.host + ":" +
                               std::to_string(spec.remote.port) + ",local=0 takes any free one)");
    }
    mavlink::LinkConfig c;
    c.signing_epoch = signing_epoch;
    c.signing_link_id = static_cast<uint8_t>(i);
    c.instance = static_cast<uint8_t>(i);
    c.mode = spec.mode;
    links.push_back(sitl::add_mavlink_link(sitl, *streams.back(), c));
    if (i > 0) links.back()->share_vehicle(*links.front());
    if (upload) links.back()->set_policy_target(upload.get());
  }
  links.front()->set_signing_key(key.data());  // the vehicle's: every link's
  char pace[64], until[64];
  if (a.speed > 0)
    std::snprintf(pace, sizeof pace, "%gx real time", a.speed);
  else
    std::snprintf(pace, sizeof pace, "as fast as possible");
  if (a.duration > 0)
    std::snprintf(until, sizeof until, "for %g s", a.duration);
  else
    std::snprintf(until, sizeof until, "until Ctrl-C");
  std::string where;
  for (size_t i = 0; i < specs.size(); ++i) {
    where += (i ? "; " : "") + std::string(specs[i].mode == mavlink::LinkMode::kOnboard ? "onboard" : "normal") +
             " link from udp port " + std::to_string(streams[i]->local_port()) + " to " + specs[i].remote.host + ":" +
             std::to_string(specs[i].remote.port);
  }
  std::fprintf(stderr, "nnfc sitl: %s, MAVLink sysid 1: %s; %s, %s\n", robot.name.c_str(), where.c_str(), pace, until);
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
  if (!a.quiet) std::fprintf(stderr, "nnfc sitl: stopped at t = %.2f s\n", sitl.time());
  for (size_t i = 0; i < links.size() && !a.quiet; ++i) {
    const auto& s = links[i]->stats();
    const auto& p = links[i]->parser_stats();
    std::fprintf(
        stderr,
        "  link %zu (to %s:%u): MAVLink out %u frames, in %u frames (%llu datagrams, %u CRC errors, %u unknown "
        "ids, %u bytes dropped), %u commands, %u setpoints, %u refused unsigned\n",
        i, specs[i].remote.host.c_str(), specs[i].remote.port, s.frames_out, s.frames_in,
        static_cast<unsigned long long>(streams[i]->datagrams_in()), p.crc_errors, p.unknown_ids, p.bytes_dropped,
        s.commands_in, s.setpoints_in, s.unsigned_refused);
  }
  if (log) log->stop_triggers();
  return 0;
}

RegisterCommand reg{
    "sitl", "Fly the vehicle in SITL, speaking MAVLink on UDP (as PX4's SITL)", [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<SitlArgs>();
      sub.add_option("--robot", a->robot, "robot config")->capture_default_str();
      sub.add_option("--params", a->params, "parameter file (default configs/params/<robot>.yaml)");
      sub.add_option("--policy", a->policy, "neural mode's policy (.tflite; default: the compiled-in one)");
      sub.add_option("--mavlink", a->mavlink,
                     "a MAVLink link, udp:HOST:PORT[,local=PORT][,mode=normal|onboard]; repeatable (default: "
                     "udp:127.0.0.1:14550,local=18570 for a ground station and "
                     "udp:127.0.0.1:14540,local=14580,mode=onboard for MAVSDK/MAVROS, as PX4's SITL)");
      sub.add_flag("--no-api-link", a->no_api_link, "only the default ground-station link (no 14540 API link)");
      sub.add_option("--signing-key", a->signing_key,
                     "MAVLink 2 signing key, 64 hex digits: commands, parameter writes and uploads must be signed");
      sub.add_option("--mavlink-local-port", a->local_port,
                     "local UDP port the first link sends from (0: any free one; default: its spec's local=, else any)")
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
