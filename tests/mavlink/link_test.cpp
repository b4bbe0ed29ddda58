// The link module (firmware/modules/mavlink/link.h) on the SITL board, with a ground station made of
// the codec on the other end of an in-memory stream: heartbeat and PX4's custom_mode values, commands
// -> vehicle_command -> COMMAND_ACK, STATUSTEXT on refusals, modes announced by name, the parameter
// protocol against the same store `nnfc params` lists, setpoints only where a mode takes them, and
// garbage that changes nothing.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <iterator>
#include <functional>
#include <memory>
#include <random>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "modules/mavlink/link.h"
#include "modules/mavlink/link_policy.h"
#include "modules/mavlink/px4_modes.h"
#include "sim/robot_config.h"
#include "sitl/controllers.h"
#include "sitl/mavlink_udp.h"
#include "sitl/neural_controller.h"
#include "sitl/param_file.h"
#include "sitl/sitl.h"

namespace mav = nnfc::mavlink;
namespace sitl = nnfc::sitl;
using nnfc::commander::Commander;

namespace {

std::string source(const std::string& rel) { return std::string(NNFC_SOURCE_DIR) + "/" + rel; }

struct MemoryStream final : mav::ByteStream {
  std::deque<std::vector<uint8_t>> in;  // datagrams to the vehicle
  std::vector<uint8_t> out;             // everything the vehicle wrote
  size_t read(uint8_t* buf, size_t cap) override {
    if (in.empty()) return 0;
    const size_t n = std::min(cap, in.front().size());
    std::memcpy(buf, in.front().data(), n);
    in.pop_front();
    return n;
  }
  size_t write(const uint8_t* d, size_t n) override {
    out.insert(out.end(), d, d + n);
    return n;
  }
};

// One ground station on one link of the vehicle: what it sends goes in, what the link sends is collected.
struct Station {
  MemoryStream stream;
  std::unique_ptr<mav::Link> link;
  mav::Sender tx;
  mav::Parser rx;
  std::vector<mav::Frame> frames;  // received since the last clear()
  mav::Signing* signer = nullptr;  // signs what send() sends

  explicit Station(mav::Sender sender) : tx(sender) {}
  void collect() {
    rx.push(stream.out.data(), stream.out.size(), [&](const mav::Frame& f) { frames.push_back(f); });
    stream.out.clear();
  }
  template <class M>
  void send(const M& m) {
    uint8_t buf[mav::kMaxFrameLength];
    static constexpr uint8_t kPlaceholder[mav::kSignatureLength] = {};
    const size_t n = tx.send(m, buf, sizeof buf, signer ? kPlaceholder : nullptr);
    if (signer) signer->sign(buf, n);
    stream.in.emplace_back(buf, buf + n);
  }
  void command(uint16_t cmd, float p1 = 0, float p2 = 0, float p3 = 0, float p7 = 0) {
    mav::msg::CommandLong c;
    c.command = cmd;
    c.target_system = 1;
    c.target_component = 1;
    c.param1 = p1, c.param2 = p2, c.param3 = p3, c.param7 = p7;
    send(c);
  }
  template <class M>
  std::vector<M> all() const {
    std::vector<M> v;
    for (const auto& f : frames)
      if (f.is<M>()) v.push_back(f.as<M>());
    return v;
  }
};

struct Gcs : Station {
  static constexpr uint8_t kSys = 255, kComp = 190;
  nnfc::sim::RobotConfig robot = nnfc::sim::load_robot_config(source("configs/robots/x500.yaml"));
  std::unique_ptr<sitl::Sitl> sim;
  std::vector<sitl::PreparedController> prepared;

  explicit Gcs(const sitl::SitlOptions& options = {}) : Station(mav::Sender(kSys, kComp)) {
    sim = std::make_unique<sitl::Sitl>(robot, options);
    // As `nnfc params` and `nnfc sitl` build the vehicle: every controller, then the robot's parameters.
    for (const auto& c : sitl::controller_registry()) prepared.push_back(c.prepare(*sim, {}));
    sitl::load_param_file(sitl::default_param_file(source("configs/robots/x500.yaml"), robot.name), sim->params(),
                          &robot);
    link = sitl::add_mavlink_link(*sim, stream);
  }
  void run(double s) {
    sim->run_for(s);
    collect();
  }
  template <class M>
  M last() const {
    auto v = all<M>();
    EXPECT_FALSE(v.empty()) << M::kName;
    return v.empty() ? M{} : v.back();
  }
  // The answer to `cmd` after running `s` seconds.
  mav::msg::CommandAck ack(uint16_t cmd, double s = 0.05) {
    frames.clear();
    run(s);
    for (const auto& a : all<mav::msg::CommandAck>())
      if (a.command == cmd) return a;
    ADD_FAILURE() << "no COMMAND_ACK for " << cmd;
    return {};
  }
  std::vector<std::string> texts() const {  // chunks of one text (the same id, not 0) joined
    std::vector<std::string> v;
    uint16_t last_id = 0;
    for (const auto& s : all<mav::msg::Statustext>()) {
      const std::string t(s.text, strnlen(s.text, sizeof s.text));
      if (s.id != 0 && s.id == last_id && s.chunk_seq > 0 && !v.empty())
        v.back() += t;
      else
        v.push_back(t);
      last_id = s.id;
    }
    return v;
  }
  uint32_t heartbeat_mode(double s = 1.1) {
    frames.clear();
    run(s);
    return last<mav::msg::Heartbeat>().custom_mode;
  }
  void arm_and_take_off(float alt = 1.5f) {
    run(0.5);
    command(400, 1);
    ASSERT_EQ(ack(400).result, 0);
    command(22, 0, 0, 0, 488.f + alt);
    ASSERT_EQ(ack(22).result, 0);
    ASSERT_TRUE(sim->run_until([&] { return sim->commander().current_mode() == Commander::kPositionMode; }, 15));
    run(1.0);
  }
};

// A loopback UDP socket on a free port, non-blocking reads: a ground station in the UDP test.
struct UdpPeer {
  int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  uint16_t port = 0;
  mav::Parser rx;
  std::vector<mav::Frame> frames;
  UdpPeer() {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ~UdpPeer() { ::close(fd); }
  void send_to(uint16_t to, const uint8_t* d, size_t n) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(to);
    EXPECT_EQ(::sendto(fd, d, n, 0, reinterpret_cast<sockaddr*>(&a), sizeof a), ssize_t(n));
  }
  void drain() {
    uint8_t buf[2048];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0;)
      rx.push(buf, size_t(n), [&](const mav::Frame& f) { frames.push_back(f); });
  }
  template <class M>
  int count() const {
    int n = 0;
    for (const auto& f : frames) n += f.is<M>();
    return n;
  }
};

// `nnfc sitl` over UDP: telemetry streams to the configured ground station; an answer to a request goes
// to the address the request came from (PX4's SITL answers its sender), here a second ground station:
// PARAM_VALUE for a read, the commander's later COMMAND_ACK, the whole parameter list.
TEST(LinkUdp, RepliesGoToTheRequestsSender) {
  UdpPeer gcs, other;
  const auto robot = nnfc::sim::load_robot_config(source("configs/robots/x500.yaml"));
  sitl::Sitl sim(robot);
  sitl::UdpStream stream({"127.0.0.1", gcs.port});
  auto link = sitl::add_mavlink_link(sim, stream);
  sim.run_for(0.1);
  mav::msg::ParamRequestRead r;
  r.target_system = 1;
  r.target_component = 1;
  r.param_index = -1;
  std::strncpy(r.param_id, "COM_OF_LOSS_T", sizeof r.param_id);
  uint8_t buf[mav::kMaxFrameLength];
  mav::Sender tx{254, 190};
  const size_t n = tx.send(r, buf, sizeof buf, nullptr);
  gcs.drain();
  gcs.frames.clear();
  other.send_to(stream.local_port(), buf, n);
  sim.run_for(1.1);
  gcs.drain();
  other.drain();
  ASSERT_EQ(other.count<mav::msg::ParamValue>(), 1);
  for (const auto& f : other.frames) {
    if (f.is<mav::msg::ParamValue>()) {
      EXPECT_EQ(std::string(f.as<mav::msg::ParamValue>().param_id, 13), "COM_OF_LOSS_T");
    }
  }
  EXPECT_EQ(other.count<mav::msg::Heartbeat>(), 0);  // streams stay with the configured remote
  EXPECT_GE(gcs.count<mav::msg::Heartbeat>(), 1);
  EXPECT_EQ(gcs.count<mav::msg::ParamValue>(), 0);
  // The commander's COMMAND_ACK comes later, and the parameter list over several runs: to the requester too.
  mav::msg::CommandLong arm;
  arm.target_system = 1;
  arm.target_component = 1;
  arm.command = 400;
  arm.param1 = 1;
  other.send_to(stream.local_port(), buf, tx.send(arm, buf, sizeof buf, nullptr));
  mav::msg::ParamRequestList list;
  list.target_system = 1;
  list.target_component = 1;
  other.send_to(stream.local_port(), buf, tx.send(list, buf, sizeof buf, nullptr));
  gcs.frames.clear();
  other.frames.clear();
  sim.run_for(1.0);
  gcs.drain();
  other.drain();
  int acks = 0;
  for (const auto& f : other.frames)
    acks += f.is<mav::msg::CommandAck>() && f.as<mav::msg::CommandAck>().command == 400;
  EXPECT_EQ(acks, 1);
  EXPECT_EQ(gcs.count<mav::msg::CommandAck>(), 0);
  EXPECT_EQ(other.count<mav::msg::ParamValue>(), sim.params().count());
  EXPECT_EQ(gcs.count<mav::msg::ParamValue>(), 0);
  EXPECT_GE(gcs.count<mav::msg::Heartbeat>(), 1);
}

constexpr uint32_t kPosctl = 3u << 16;
constexpr uint32_t kAutoTakeoff = 4u << 16 | 2u << 24;
constexpr uint32_t kNeural = 4u << 16 | 11u << 24;  // AUTO.EXTERNAL1
constexpr uint32_t kOffboard = 6u << 16;

TEST(Px4Modes, Encoding) {
  EXPECT_EQ(mav::px4::custom_mode(mav::px4::kMainPosctl), 0x00030000u);
  EXPECT_EQ(mav::px4::custom_mode(mav::px4::kMainAuto, mav::px4::kAutoExternal1), 0x0B040000u);
  EXPECT_EQ(mav::px4::external_custom_mode(0), kNeural);
  EXPECT_EQ(mav::px4::builtin_custom_mode("offboard"), kOffboard);
}

TEST(Link, HeartbeatWithPx4ModeEncoding) {
  Gcs g;
  g.frames.clear();
  g.run(2.05);
  auto hb = g.all<mav::msg::Heartbeat>();
  ASSERT_GE(hb.size(), 2u);  // 1 Hz
  EXPECT_LE(hb.size(), 3u);
  EXPECT_EQ(hb.back().autopilot, 12);  // MAV_AUTOPILOT_PX4
  EXPECT_EQ(hb.back().type, 2);        // MAV_TYPE_QUADROTOR
  EXPECT_EQ(hb.back().custom_mode, kPosctl);
  EXPECT_EQ(hb.back().base_mode & 1, 1);    // custom mode enabled
  EXPECT_EQ(hb.back().base_mode & 128, 0);  // not armed
  EXPECT_EQ(g.frames.back().sysid, 1);
  for (auto* name : {"SYS_STATUS", "ATTITUDE_QUATERNION", "LOCAL_POSITION_NED", "GLOBAL_POSITION_INT", "ALTITUDE",
                     "ACTUATOR_OUTPUT_STATUS"}) {
    bool seen = false;
    for (const auto& f : g.frames) seen = seen || std::strcmp(g.rx.find(f.msgid)->name, name) == 0;
    EXPECT_TRUE(seen) << name;
  }
}

TEST(Link, CommandsBecomeTopicsAndAcks) {
  Gcs g;
  g.run(0.5);
  g.command(400, 1);
  const auto a = g.ack(400);
  EXPECT_EQ(a.result, 0);
  EXPECT_EQ(a.target_system, Gcs::kSys);
  EXPECT_EQ(a.target_component, Gcs::kComp);
  EXPECT_TRUE(g.sim->commander().armed());
  EXPECT_EQ(g.sim->topics().vehicle_command.latest().command, 400u);
  EXPECT_EQ(g.sim->topics().vehicle_command.latest().source, mav::Link::kCommandSource);
  g.frames.clear();
  g.run(1.1);
  EXPECT_EQ(g.last<mav::msg::Heartbeat>().base_mode & 128, 128);
  // Takeoff: param7 AMSL above the fixed home (488 m) -> metres above the arming point.
  g.command(22, 0, 0, 0, 489.5f);
  EXPECT_EQ(g.ack(22).result, 0);
  EXPECT_FLOAT_EQ(g.sim->topics().vehicle_command.latest().param7, 1.5f);
  EXPECT_EQ(g.heartbeat_mode(), kAutoTakeoff);
  ASSERT_TRUE(g.sim->run_until([&] { return g.sim->commander().current_mode() == Commander::kPositionMode; }, 15));
  EXPECT_EQ(g.heartbeat_mode(), kPosctl);
  EXPECT_NEAR(g.last<mav::msg::GlobalPositionInt>().relative_alt, 1500, 150);
  EXPECT_NEAR(g.last<mav::msg::Altitude>().altitude_amsl, 489.5f, 0.15f);
  // Into the neural mode by PX4's numbers, out to offboard, land.
  g.command(176, 1, 4, 11);
  EXPECT_EQ(g.ack(176).result, 0);
  EXPECT_EQ(g.sim->commander().mode(g.sim->commander().current_mode()).name(), std::string("neural"));
  EXPECT_EQ(g.heartbeat_mode(), kNeural);
  EXPECT_EQ(g.last<mav::msg::CurrentMode>().custom_mode, kNeural);
  g.command(176, 1, 6, 0);
  EXPECT_EQ(g.ack(176).result, 0);
  EXPECT_EQ(g.sim->commander().current_mode(), Commander::kOffboardMode);
  g.command(21);
  EXPECT_EQ(g.ack(21).result, 0);
  EXPECT_EQ(g.sim->commander().current_mode(), Commander::kLandMode);
}

// EXTENDED_SYS_STATE (245) at 1 Hz, as PX4 reports it (QGroundControl's and MAVSDK's landed state):
// MAV_LANDED_STATE typed here (common.xml: ON_GROUND 1, IN_AIR 2, TAKEOFF 3, LANDING 4), vtol_state
// UNDEFINED (0) on a multicopter.
TEST(Link, ExtendedSysStateReportsTheLandedState) {
  Gcs g;
  auto landed = [&] {  // asked for now (REQUEST_MESSAGE), not waiting for the next one
    g.command(512, 245);
    EXPECT_EQ(g.ack(512).result, 0);
    const auto v = g.all<mav::msg::ExtendedSysState>();
    EXPECT_FALSE(v.empty());
    for (const auto& e : v) EXPECT_EQ(e.vtol_state, 0);
    return v.empty() ? -1 : int(v.back().landed_state);
  };
  g.frames.clear();
  g.run(2.05);
  EXPECT_GE(g.all<mav::msg::ExtendedSysState>().size(), 2u);  // 1 Hz
  EXPECT_LE(g.all<mav::msg::ExtendedSysState>().size(), 3u);
  EXPECT_EQ(g.last<mav::msg::ExtendedSysState>().landed_state, 1);  // ON_GROUND, disarmed
  g.command(512, 245);                                              // REQUEST_MESSAGE answers it at once
  EXPECT_EQ(g.ack(512).result, 0);
  EXPECT_EQ(g.all<mav::msg::ExtendedSysState>().size(), 1u);
  g.command(400, 1);
  ASSERT_EQ(g.ack(400).result, 0);
  EXPECT_EQ(landed(), 1);  // armed on the ground
  g.command(22, 0, 0, 0, 488.f + 3.f);
  ASSERT_EQ(g.ack(22).result, 0);
  ASSERT_TRUE(g.sim->run_until([&] { return !g.sim->commander().landed(); }, 5));
  EXPECT_EQ(landed(), 3);  // TAKEOFF
  ASSERT_TRUE(g.sim->run_until([&] { return g.sim->commander().current_mode() == Commander::kPositionMode; }, 15));
  EXPECT_EQ(landed(), 2);  // IN_AIR
  g.command(21);
  ASSERT_EQ(g.ack(21).result, 0);
  EXPECT_EQ(landed(), 4);  // LANDING
  ASSERT_TRUE(g.sim->run_until([&] { return g.sim->commander().landed(); }, 30));
  EXPECT_EQ(landed(), 1);  // ON_GROUND again
}

// HOME_POSITION (242): the fixed home (PX4 SITL's 47.397742, 8.545594, 488 m; lat/lon in 1e-7 degrees,
// altitude in mm AMSL) with x/y/z 0 before arming, then the takeoff point the commander sets at arming,
// sent at once; every 2 s; on REQUEST_MESSAGE 242 and GET_HOME_POSITION (410) after an ACCEPTED ack.
TEST(Link, HomePositionIsTheFixedHomeThenTheTakeoffPoint) {
  Gcs g;
  g.run(0.1);
  for (uint16_t cmd : {uint16_t{512}, uint16_t{410}}) {
    g.command(cmd, cmd == 512 ? 242 : 0);
    EXPECT_EQ(g.ack(cmd).result, 0) << cmd;
    ASSERT_FALSE(g.all<mav::msg::HomePosition>().empty()) << cmd;
    const auto h = g.last<mav::msg::HomePosition>();
    EXPECT_EQ(h.latitude, 473977420);
    EXPECT_EQ(h.longitude, 85455940);
    EXPECT_EQ(h.altitude, 488000);
    EXPECT_EQ(h.x, 0.f);
    EXPECT_EQ(h.y, 0.f);
    EXPECT_EQ(h.z, 0.f);
    EXPECT_EQ(h.q[0], 1.f);
    EXPECT_EQ(h.q[1], 0.f);
    EXPECT_EQ(h.q[2], 0.f);
    EXPECT_EQ(h.q[3], 0.f);
    EXPECT_EQ(h.approach_x, 0.f);
    EXPECT_EQ(h.approach_z, 0.f);
  }
  g.frames.clear();
  g.run(4.05);
  EXPECT_GE(g.all<mav::msg::HomePosition>().size(), 2u);  // every 2 s
  EXPECT_LE(g.all<mav::msg::HomePosition>().size(), 3u);
  g.command(400, 1);
  EXPECT_EQ(g.ack(400, 0.1).result, 0);  // before the next 2 s one
  const auto& home = g.sim->topics().home_position.latest();
  ASSERT_NE(home.timestamp, 0u);
  const auto hs = g.all<mav::msg::HomePosition>();
  ASSERT_FALSE(hs.empty()) << "sent when home is set";
  const auto h = hs.back();
  EXPECT_EQ(h.x, home.x);
  EXPECT_EQ(h.y, home.y);
  EXPECT_EQ(h.z, home.z);
  EXPECT_NEAR(h.altitude, 488000 - home.z * 1000, 1);
  const auto gp = g.last<mav::msg::GlobalPositionInt>();  // standing at home: the same place
  EXPECT_NEAR(h.latitude, gp.lat, 2);
  EXPECT_NEAR(h.longitude, gp.lon, 2);
  EXPECT_NEAR(h.altitude, gp.alt, 5);
}

// MAV_CMD_SET_MESSAGE_INTERVAL (511) / GET_MESSAGE_INTERVAL (510), as MAVSDK's rate setters use them:
// param1 the message id, param2 the interval in us (-1 off, 0 the default); MESSAGE_INTERVAL (244) says
// -1 for a disabled stream, 0 for a message not streamed. The heartbeat stays at 1 Hz.
TEST(Link, MessageIntervalsSetAndGet) {
  Gcs g;
  g.run(0.1);
  auto count = [&](uint32_t id, double s) {
    g.frames.clear();
    g.run(s);
    int n = 0;
    for (const auto& f : g.frames) n += f.msgid == id;
    return n;
  };
  auto interval = [&](uint32_t id) {
    g.command(510, float(id));
    EXPECT_EQ(g.ack(510).result, 0) << id;
    const auto v = g.all<mav::msg::MessageInterval>();
    EXPECT_EQ(v.size(), 1u) << id;
    if (v.empty()) return -2;
    EXPECT_EQ(v[0].message_id, id);
    return int(v[0].interval_us);
  };
  EXPECT_EQ(interval(33), 100000);  // GLOBAL_POSITION_INT, 10 Hz
  EXPECT_EQ(interval(245), 1000000);
  EXPECT_EQ(interval(0), 1000000);  // HEARTBEAT
  EXPECT_EQ(interval(148), 0);      // AUTOPILOT_VERSION: not streamed
  g.command(511, 33, 500000);
  EXPECT_EQ(g.ack(511).result, 0);
  EXPECT_EQ(interval(33), 500000);
  const int slow = count(33, 2.05);
  EXPECT_GE(slow, 4);
  EXPECT_LE(slow, 5);
  g.command(511, 33, -1);
  EXPECT_EQ(g.ack(511).result, 0);
  EXPECT_EQ(interval(33), -1);
  EXPECT_EQ(count(33, 1.0), 0);
  const int altitude = count(141, 1.0);  // ALTITUDE keeps its own rate
  EXPECT_GE(altitude, 9);
  EXPECT_LE(altitude, 11);
  g.command(511, 33, 0);
  EXPECT_EQ(g.ack(511).result, 0);
  EXPECT_EQ(interval(33), 100000);
  const int back = count(33, 1.0);
  EXPECT_GE(back, 9);
  EXPECT_LE(back, 11);
  g.command(511, 245, 200000);  // EXTENDED_SYS_STATE at 5 Hz
  EXPECT_EQ(g.ack(511).result, 0);
  const int fast = count(245, 1.0);
  EXPECT_GE(fast, 4);
  EXPECT_LE(fast, 6);
  // Refused: the heartbeat, a message not streamed, an interval below -1.
  g.command(511, 0, 100000);
  EXPECT_EQ(g.ack(511).result, 2);  // DENIED
  EXPECT_EQ(g.texts().back(), "SET_MESSAGE_INTERVAL: message 0 is fixed at 1 Hz");
  g.command(511, 148, 100000);
  EXPECT_EQ(g.ack(511).result, 2);
  EXPECT_EQ(g.texts().back(), "SET_MESSAGE_INTERVAL: message 148 is not streamed");
  g.command(511, 33, -5);
  EXPECT_EQ(g.ack(511).result, 2);
  EXPECT_EQ(interval(33), 100000);
  const int heartbeats = count(0, 2.05);
  EXPECT_GE(heartbeats, 2);
  EXPECT_LE(heartbeats, 3);
}

// COMMAND_INT (75) handled as COMMAND_LONG, with its COMMAND_ACK: arm, takeoff (z in the frame's terms:
// MAV_FRAME_GLOBAL_RELATIVE_ALT_INT 6 above home, GLOBAL_INT 5 AMSL; a local frame refused), DO_SET_MODE,
// REQUEST_MESSAGE, land; another system's command unanswered.
TEST(Link, CommandIntIsHandledAsCommandLong) {
  auto cmd_int = [](Gcs& g, uint16_t cmd, uint8_t frame, float p1 = 0, float p2 = 0, float p3 = 0, float z = 0,
                    uint8_t target = 1) {
    mav::msg::CommandInt c;
    c.command = cmd;
    c.target_system = target;
    c.target_component = 1;
    c.frame = frame;
    c.param1 = p1, c.param2 = p2, c.param3 = p3, c.z = z;
    c.param4 = NAN;
    c.x = 473977420, c.y = 85455940;
    g.send(c);
  };
  Gcs g;
  g.run(0.5);
  cmd_int(g, 400, 2, 1);  // arm (MAV_FRAME_MISSION: no position)
  const auto a = g.ack(400);
  EXPECT_EQ(a.result, 0);
  EXPECT_EQ(a.target_system, Gcs::kSys);
  EXPECT_TRUE(g.sim->commander().armed());
  cmd_int(g, 22, 1, 0, 0, 0, -2.f);  // takeoff in MAV_FRAME_LOCAL_NED: refused
  EXPECT_EQ(g.ack(22).result, 2);
  EXPECT_EQ(g.texts().back(), "COMMAND_INT NAV_TAKEOFF: frame not global");
  cmd_int(g, 22, 6, 0, 0, 0, 2.5f);  // 2.5 m above home
  EXPECT_EQ(g.ack(22).result, 0);
  EXPECT_FLOAT_EQ(g.sim->topics().vehicle_command.latest().param7, 2.5f);
  EXPECT_EQ(g.heartbeat_mode(), kAutoTakeoff);
  ASSERT_TRUE(g.sim->run_until([&] { return g.sim->commander().current_mode() == Commander::kPositionMode; }, 15));
  cmd_int(g, 176, 2, 1, 4, 11);  // DO_SET_MODE neural
  EXPECT_EQ(g.ack(176).result, 0);
  EXPECT_EQ(g.heartbeat_mode(), kNeural);
  cmd_int(g, 512, 2, 242);  // REQUEST_MESSAGE HOME_POSITION
  EXPECT_EQ(g.ack(512).result, 0);
  EXPECT_FALSE(g.all<mav::msg::HomePosition>().empty());
  cmd_int(g, 21, 2, 0, 0, 0, 0, 7);  // land, for system 7: not ours
  g.frames.clear();
  g.run(0.1);
  EXPECT_TRUE(g.all<mav::msg::CommandAck>().empty());
  cmd_int(g, 21, 6);
  EXPECT_EQ(g.ack(21).result, 0);
  EXPECT_EQ(g.sim->commander().current_mode(), Commander::kLandMode);
  cmd_int(g, 31000, 2);
  EXPECT_EQ(g.ack(31000).result, 3);  // UNSUPPORTED, as COMMAND_LONG
  // GLOBAL_INT: z AMSL, as COMMAND_LONG's param7.
  Gcs h;
  h.run(0.5);
  cmd_int(h, 400, 2, 1);
  EXPECT_EQ(h.ack(400).result, 0);
  cmd_int(h, 22, 5, 0, 0, 0, 488.f + 1.75f);
  EXPECT_EQ(h.ack(22).result, 0);
  EXPECT_FLOAT_EQ(h.sim->topics().vehicle_command.latest().param7, 1.75f);
  h.command(512, 148);
  EXPECT_EQ(h.ack(512).result, 0);
  EXPECT_EQ(h.last<mav::msg::AutopilotVersion>().capabilities & 8, 8u) << "MAV_PROTOCOL_CAPABILITY_COMMAND_INT";
}

// ACTUATOR_OUTPUT_STATUS and SERVO_OUTPUT_RAW carry what PX4 puts on its PWM outputs: PWM_MAIN_DISn (1000 us)
// while disarmed, the motor command 0..1 mapped onto PWM_MAIN_MINn..MAXn (1000..2000 us) while armed;
// active = the number of outputs (as PX4's noutputs); time_usec the motor command's; unused outputs 0.
TEST(Link, ActuatorOutputsArePx4sPwmMicroseconds) {
  Gcs g;
  std::map<uint64_t, std::array<float, 8>> commands;  // actuator_motors by timestamp
  g.sim->add_step_observer([&](const sitl::Sitl& s) {
    const auto& m = g.sim->topics().actuator_motors.latest();
    (void)s;
    std::array<float, 8> c;
    std::copy(std::begin(m.control), std::end(m.control), c.begin());
    if (m.timestamp) commands[m.timestamp] = c;
  });
  g.frames.clear();
  g.run(2.05);
  auto outputs = g.all<mav::msg::ActuatorOutputStatus>();
  ASSERT_GE(outputs.size(), 20u);  // 10 Hz
  for (const auto& o : outputs) {
    EXPECT_EQ(o.active, 4u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(o.actuator[i], 1000.f) << "disarmed: PWM_MAIN_DIS";
    for (int i = 4; i < 32; ++i) EXPECT_EQ(o.actuator[i], 0.f) << "unused";
  }
  auto servos = g.all<mav::msg::ServoOutputRaw>();
  ASSERT_GE(servos.size(), 2u);  // 1 Hz (PX4's SERVO_OUTPUT_RAW_0 on a ground station link)
  EXPECT_LE(servos.size(), 3u);
  EXPECT_EQ(servos.back().port, 0);
  EXPECT_EQ(servos.back().servo1_raw, 1000);
  EXPECT_EQ(servos.back().servo4_raw, 1000);
  EXPECT_EQ(servos.back().servo5_raw, 0);
  g.arm_and_take_off();
  g.frames.clear();
  g.run(2.05);
  outputs = g.all<mav::msg::ActuatorOutputStatus>();
  ASSERT_GE(outputs.size(), 20u);
  int matched = 0;
  for (const auto& o : outputs) {
    const auto it = commands.find(o.time_usec);
    ASSERT_NE(it, commands.end()) << "time_usec is the motor command's";
    for (int i = 0; i < 4; ++i) {
      const float c = std::clamp(it->second[i], 0.f, 1.f);
      EXPECT_EQ(o.actuator[i], std::lrint(1000.f + 1000.f * c)) << i;
      EXPECT_GT(o.actuator[i], 1100.f) << "hovering";
      EXPECT_LT(o.actuator[i], 1900.f);
    }
    ++matched;
  }
  EXPECT_EQ(matched, int(outputs.size()));
  servos = g.all<mav::msg::ServoOutputRaw>();
  ASSERT_FALSE(servos.empty());
  const auto& sv = servos.back();
  const auto it = commands.find(uint64_t(sv.time_usec));
  ASSERT_NE(it, commands.end());
  const uint16_t raw[4] = {sv.servo1_raw, sv.servo2_raw, sv.servo3_raw, sv.servo4_raw};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(raw[i], std::lrint(1000.f + 1000.f * std::clamp(it->second[i], 0.f, 1.f)));
  // Disarmed again (landed): the disarmed value.
  g.command(21);
  ASSERT_EQ(g.ack(21).result, 0);
  ASSERT_TRUE(g.sim->run_until([&] { return !g.sim->commander().armed(); }, 20));
  g.frames.clear();
  g.run(0.5);
  EXPECT_EQ(g.last<mav::msg::ActuatorOutputStatus>().actuator[2], 1000.f);
}

// VFR_HUD at 4 Hz (PX4's rate on a ground station link) as PX4 fills it: airspeed NaN (no sensor), the
// horizontal speed, heading in whole degrees 0..359, throttle 100 |thrust setpoint| while armed, altitude
// AMSL, climb -vz; SET_MESSAGE_INTERVAL covers it.
TEST(Link, VfrHudAsPx4FillsIt) {
  Gcs g;
  g.frames.clear();
  g.run(2.05);
  auto huds = g.all<mav::msg::VfrHud>();
  EXPECT_GE(huds.size(), 8u);
  EXPECT_LE(huds.size(), 9u);
  ASSERT_FALSE(huds.empty());
  EXPECT_TRUE(std::isnan(huds.back().airspeed));
  EXPECT_EQ(huds.back().throttle, 0) << "disarmed";
  EXPECT_NEAR(huds.back().alt, 488.f, 0.05f);
  g.arm_and_take_off(2.0f);
  // Offboard, 1.5 m north-east and yawed to -60 degrees (300 in VFR_HUD's 0..360).
  mav::msg::SetPositionTargetLocalNed s{};
  s.target_system = 1, s.target_component = 1, s.coordinate_frame = 1;
  s.type_mask = 0x09F8;  // position and yaw (velocity, acceleration, yaw rate ignored)
  s.x = 1.5f, s.y = 1.5f, s.z = -2.0f, s.yaw = -60.f * float(M_PI) / 180.f;
  g.send(s);
  g.command(176, 1, 6, 0);
  g.run(0.05);
  // While it moves: each field within what the estimate and the thrust setpoint were during the 50 ms
  // in which it was sent.
  struct Range {
    float lo = 1e9f, hi = -1e9f;
    void add(float v) { lo = std::min(lo, v), hi = std::max(hi, v); }
    bool holds(float v, float eps) const { return v >= lo - eps && v <= hi + eps; }
  };
  Range speed, climb, alt, throttle;
  auto sample = [&] {
    const auto& l = g.sim->topics().vehicle_local_position.latest();
    speed.add(std::hypot(l.vx, l.vy)), climb.add(-l.vz), alt.add(488.f - l.z);
    const auto& sp = g.sim->topics().vehicle_thrust_setpoint.latest();
    throttle.add(100.f * std::sqrt(sp.xyz[0] * sp.xyz[0] + sp.xyz[1] * sp.xyz[1] + sp.xyz[2] * sp.xyz[2]));
  };
  g.sim->add_step_observer([&](const sitl::Sitl&) { sample(); });
  bool moving = false;
  int checked = 0;
  mav::msg::VfrHud h{};
  for (int i = 0; i < 120; ++i) {
    g.send(s);
    g.frames.clear();
    speed = climb = alt = throttle = Range{};
    sample();  // what the link may still read in the first step
    g.run(0.05);
    const auto v = g.all<mav::msg::VfrHud>();
    if (v.empty()) continue;
    ++checked;
    EXPECT_TRUE(speed.holds(v.back().groundspeed, 1e-4f))
        << v.back().groundspeed << " " << speed.lo << ".." << speed.hi;
    EXPECT_TRUE(climb.holds(v.back().climb, 1e-4f)) << v.back().climb;
    EXPECT_TRUE(alt.holds(v.back().alt, 1e-3f)) << v.back().alt;
    EXPECT_TRUE(throttle.holds(v.back().throttle, 1.f))
        << v.back().throttle << " " << throttle.lo << ".." << throttle.hi;
    EXPECT_GT(v.back().throttle, 10);
    moving = moving || v.back().groundspeed > 0.3f;
    h = v.back();
  }
  EXPECT_GE(checked, 20);
  EXPECT_TRUE(moving);
  EXPECT_EQ(g.sim->commander().current_mode(), Commander::kOffboardMode);
  EXPECT_GE(h.heading, 298);
  EXPECT_LE(h.heading, 301);
  EXPECT_NEAR(h.alt, 490.f, 0.1f);
  EXPECT_LT(h.groundspeed, 0.1f);
  // SET_MESSAGE_INTERVAL: 10 Hz, then off.
  g.command(511, 74, 100000);
  EXPECT_EQ(g.ack(511).result, 0);
  g.frames.clear();
  g.run(1.0);
  EXPECT_GE(g.all<mav::msg::VfrHud>().size(), 9u);
  g.command(511, 74, -1);
  EXPECT_EQ(g.ack(511).result, 0);
  g.frames.clear();
  g.run(1.0);
  EXPECT_TRUE(g.all<mav::msg::VfrHud>().empty());
}

// The simulator's battery model (sim/battery.h) as the SITL board reports it: SYS_STATUS's battery fields
// and BATTERY_STATUS (0.5 Hz, PX4's rate) with PX4's conventions; the pack's voltage falls and the drawn
// charge rises in flight.
TEST(Link, BatteryFromTheSimulatorsModel) {
  Gcs g;
  g.frames.clear();
  g.run(4.05);
  const auto ss = g.last<mav::msg::SysStatus>();
  constexpr uint32_t kBatterySensor = 1u << 25;  // MAV_SYS_STATUS_SENSOR_BATTERY
  EXPECT_EQ(ss.onboard_control_sensors_present & kBatterySensor, kBatterySensor);
  EXPECT_EQ(ss.onboard_control_sensors_health & kBatterySensor, kBatterySensor);
  const auto& battery = g.sim->battery();
  EXPECT_NEAR(ss.voltage_battery, battery.voltage() * 1000, 5);
  EXPECT_NEAR(ss.current_battery, 50, 2) << "cA: the avionics' 0.5 A, motors off";
  EXPECT_EQ(ss.battery_remaining, 100);
  auto all = g.all<mav::msg::BatteryStatus>();
  EXPECT_GE(all.size(), 2u);
  EXPECT_LE(all.size(), 3u);
  ASSERT_FALSE(all.empty());
  auto b = all.back();
  EXPECT_EQ(b.id, 0);
  EXPECT_EQ(b.battery_function, 1);  // MAV_BATTERY_FUNCTION_ALL
  EXPECT_EQ(b.type, 1);              // MAV_BATTERY_TYPE_LIPO
  EXPECT_EQ(b.temperature, INT16_MAX) << "unknown";
  EXPECT_EQ(b.energy_consumed, -1);
  EXPECT_EQ(b.charge_state, 1);  // OK
  EXPECT_EQ(b.battery_remaining, 100);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(b.voltages[i], 4200, 2) << "a full cell at rest";
  for (int i = 4; i < 10; ++i) EXPECT_EQ(b.voltages[i], UINT16_MAX) << "no cell " << i;
  for (int i = 0; i < 4; ++i) EXPECT_EQ(b.voltages_ext[i], 0);
  const int32_t consumed_idle = b.current_consumed;
  g.arm_and_take_off();
  g.frames.clear();
  g.run(10.05);
  b = g.last<mav::msg::BatteryStatus>();
  EXPECT_GT(b.current_battery, 800) << "hover: 8 A and more";
  EXPECT_LT(b.current_battery, 2000);
  EXPECT_LT(b.voltages[0], 4170) << "sags under load";
  EXPECT_GT(b.current_consumed, consumed_idle + 20) << "mAh drawn";
  // Sent within the last 2 s (12 A: at most 7 mAh ago).
  EXPECT_LE(b.current_consumed, std::lrint(g.sim->battery().discharged_mah()));
  EXPECT_GE(b.current_consumed, std::lrint(g.sim->battery().discharged_mah()) - 8);
  EXPECT_LE(b.battery_remaining, 100);
  EXPECT_GE(b.battery_remaining, 98);
  const auto s2 = g.last<mav::msg::SysStatus>();
  EXPECT_NEAR(s2.voltage_battery, b.voltages[0] * 4, 60);
  EXPECT_GT(s2.current_battery, 800);
  // REQUEST_MESSAGE BATTERY_STATUS answers at once.
  g.command(512, 147);
  EXPECT_EQ(g.ack(512).result, 0);
  EXPECT_FALSE(g.all<mav::msg::BatteryStatus>().empty());
}

// REQUEST_MESSAGE (512) answers every streamed message at once, also with its stream switched off
// (QGroundControl and MAVSDK ask for some of them on connection), each exactly once, ACCEPTED first.
TEST(Link, RequestMessageAnswersEveryStreamedMessage) {
  Gcs g;
  g.command(512, mav::msg::LocalPositionNed::kId);  // before the first estimate
  const auto early = g.ack(512, 0.001);
  EXPECT_EQ(early.result, 1) << "TEMPORARILY_REJECTED";
  EXPECT_TRUE(g.all<mav::msg::LocalPositionNed>().empty());
  ASSERT_FALSE(g.texts().empty());
  EXPECT_EQ(g.texts().back(), "REQUEST_MESSAGE: message 32 has no data yet");
  g.run(1.0);
  const uint32_t streamed[] = {mav::msg::SysStatus::kId,
                               mav::msg::AttitudeQuaternion::kId,
                               mav::msg::LocalPositionNed::kId,
                               mav::msg::GlobalPositionInt::kId,
                               mav::msg::Altitude::kId,
                               mav::msg::ActuatorOutputStatus::kId,
                               mav::msg::ServoOutputRaw::kId,
                               mav::msg::VfrHud::kId,
                               mav::msg::BatteryStatus::kId,
                               mav::msg::CurrentMode::kId,
                               mav::msg::AvailableModesMonitor::kId,
                               mav::msg::ExtendedSysState::kId,
                               mav::msg::HomePosition::kId};
  for (uint32_t id : streamed) {
    g.command(511, static_cast<float>(id), -1);  // SET_MESSAGE_INTERVAL: off
    ASSERT_EQ(g.ack(511).result, 0) << id;
  }
  g.frames.clear();
  g.run(2.5);
  auto count = [&](uint32_t id) {
    return std::count_if(g.frames.begin(), g.frames.end(), [&](const mav::Frame& f) { return f.msgid == id; });
  };
  for (uint32_t id : streamed) EXPECT_EQ(count(id), 0) << id << " switched off";
  for (uint32_t id : streamed) {
    g.command(512, static_cast<float>(id));
    const auto a = g.ack(512);  // clears frames, runs 50 ms
    EXPECT_EQ(a.result, 0) << id;
    EXPECT_EQ(count(id), 1) << id;
  }
  // What the answers say is the vehicle now: on the ground at the local origin, 488 m AMSL.
  g.command(512, mav::msg::LocalPositionNed::kId);
  g.ack(512);
  EXPECT_NEAR(g.last<mav::msg::LocalPositionNed>().z, g.sim->topics().vehicle_local_position.latest().z, 0.05);
  g.command(512, mav::msg::VfrHud::kId);
  g.ack(512);
  EXPECT_NEAR(g.last<mav::msg::VfrHud>().alt, 488.f, 0.2f);
  g.command(512, mav::msg::AttitudeQuaternion::kId);
  g.ack(512);
  EXPECT_NEAR(g.last<mav::msg::AttitudeQuaternion>().q1, 1.f, 0.01f) << "level";
}

// A board without a battery (here the simulator's switched off: cells 0): SYS_STATUS says unknown as the
// MAVLink spec has it (UINT16_MAX mV, -1 cA, -1 %), no battery sensor bit, no BATTERY_STATUS.
TEST(Link, NoBatteryReportedAsUnknown) {
  sitl::SitlOptions o;
  o.battery.cells = 0;
  Gcs g(o);
  g.frames.clear();
  g.run(3.05);
  const auto ss = g.last<mav::msg::SysStatus>();
  EXPECT_EQ(ss.voltage_battery, UINT16_MAX);
  EXPECT_EQ(ss.current_battery, -1);
  EXPECT_EQ(ss.battery_remaining, -1);
  EXPECT_EQ(ss.onboard_control_sensors_present & (1u << 25), 0u);
  EXPECT_TRUE(g.all<mav::msg::BatteryStatus>().empty());
  g.command(512, 147);              // REQUEST_MESSAGE BATTERY_STATUS: refused, nothing to report
  EXPECT_EQ(g.ack(512).result, 3);  // MAV_RESULT_UNSUPPORTED
  EXPECT_TRUE(g.all<mav::msg::BatteryStatus>().empty());
  EXPECT_EQ(g.texts().back(), "REQUEST_MESSAGE: this vehicle has no battery");
}

// COM_POS_FS_DELAY is PX4's INT32 (whole seconds): PARAM_VALUE type INT32, its bytes in the float field;
// a bytewise PARAM_SET reaches the commander.
TEST(Link, PositionFailsafeDelayIsInt32) {
  Gcs g;
  auto read = [&] {
    mav::msg::ParamRequestRead r{};
    r.target_system = 1, r.target_component = 1, r.param_index = -1;
    std::memcpy(r.param_id, "COM_POS_FS_DELAY", 16);  // 16 characters: no terminator
    g.send(r);
    g.frames.clear();
    g.run(0.01);
    return g.last<mav::msg::ParamValue>();
  };
  auto v = read();
  EXPECT_EQ(std::string(v.param_id, strnlen(v.param_id, 16)), "COM_POS_FS_DELAY");
  EXPECT_EQ(v.param_type, 6);  // MAV_PARAM_TYPE_INT32
  int32_t x;
  std::memcpy(&x, &v.param_value, 4);
  EXPECT_EQ(x, 1) << "PX4's default: 1 s";
  mav::msg::ParamSet s{};
  s.target_system = 1, s.target_component = 1, s.param_type = 6;
  std::memcpy(s.param_id, "COM_POS_FS_DELAY", 16);
  const int32_t three = 3;
  std::memcpy(&s.param_value, &three, 4);
  g.send(s);
  g.frames.clear();
  g.run(0.01);
  EXPECT_EQ(g.sim->params().get_int(g.sim->params().find("COM_POS_FS_DELAY")), 3);
  v = read();
  std::memcpy(&x, &v.param_value, 4);
  EXPECT_EQ(x, 3);
}

TEST(Link, RefusalsAnswerWithAckAndStatustext) {
  Gcs g;
  g.run(0.5);
  // The commander refuses (disarmed): its reason comes back as STATUSTEXT.
  g.command(176, 1, 4, 11);
  EXPECT_EQ(g.ack(176).result, 2);  // MAV_RESULT_DENIED
  ASSERT_FALSE(g.texts().empty());
  EXPECT_EQ(g.texts().back(), g.sim->topics().vehicle_command_ack.latest().reason);
  EXPECT_EQ(g.texts().back(), "mode needs an armed, flying vehicle");
  EXPECT_EQ(g.all<mav::msg::Statustext>().back().severity, 4);  // WARNING
  // The link refuses: no such PX4 mode.
  g.command(176, 1, 4, 5);
  EXPECT_EQ(g.ack(176).result, 2);
  EXPECT_EQ(g.texts().back(), "DO_SET_MODE: no mode 4.5");
  g.command(400, 0);  // disarm while disarmed: accepted
  EXPECT_EQ(g.ack(400).result, 0);
  g.command(31000);
  EXPECT_EQ(g.ack(31000).result, 3);  // MAV_RESULT_UNSUPPORTED
  EXPECT_EQ(g.texts().back(), "command 31000 unsupported");
  EXPECT_FALSE(g.sim->commander().armed());
}

TEST(Link, FailsafeReportedAsStatustext) {
  Gcs g;
  g.arm_and_take_off();
  g.command(176, 1, 6, 0);  // offboard without setpoints: COM_OF_LOSS_T later, failsafe
  EXPECT_EQ(g.ack(176).result, 0);
  g.frames.clear();
  g.run(1.5);
  EXPECT_EQ(g.sim->commander().current_mode(), Commander::kPositionMode);
  bool seen = false;
  for (const auto& t : g.texts()) seen = seen || t.find("offboard setpoints lost") != std::string::npos;
  EXPECT_TRUE(seen);
}

TEST(Link, AvailableModesNameTheNeuralMode) {
  Gcs g;
  g.run(0.1);
  g.command(512, 435);  // MAV_CMD_REQUEST_MESSAGE AVAILABLE_MODES, all
  EXPECT_EQ(g.ack(512).result, 0);
  const auto modes = g.all<mav::msg::AvailableModes>();
  ASSERT_EQ(int(modes.size()), g.sim->commander().mode_count() - 1);  // all but descend (below)
  bool neural = false;
  for (const auto& m : modes) {
    EXPECT_EQ(m.number_modes, modes.size());
    if (std::string(m.mode_name) == "neural") neural = m.custom_mode == kNeural;
  }
  EXPECT_TRUE(neural);
}

// AVAILABLE_MODES' standard_mode in MAVLink's numbers (common.xml MAV_STANDARD_MODE: POSITION_HOLD 1,
// LAND 7, TAKEOFF 8; typed here, not taken from the generated header, so a wrong generator fails too);
// every listed custom_mode once: descend, which reports AUTO.LAND as PX4's Descend does, is not listed
// (PX4 lists no Descend either), so a ground station's mode list has one "land".
TEST(Link, AvailableModesStandardModesAreMavlinks) {
  Gcs g;
  g.run(0.1);
  g.command(512, 435);
  EXPECT_EQ(g.ack(512).result, 0);
  std::map<std::string, mav::msg::AvailableModes> by_name;
  std::set<uint32_t> customs;
  for (const auto& m : g.all<mav::msg::AvailableModes>()) {
    by_name[m.mode_name] = m;
    EXPECT_TRUE(customs.insert(m.custom_mode).second) << m.mode_name << " repeats a custom_mode";
  }
  EXPECT_EQ(by_name.count("descend"), 0u);
  ASSERT_EQ(by_name.count("land"), 1u);
  EXPECT_EQ(by_name["land"].standard_mode, 7);
  EXPECT_EQ(by_name["takeoff"].standard_mode, 8);
  EXPECT_EQ(by_name["position"].standard_mode, 1);
  EXPECT_EQ(by_name["offboard"].standard_mode, 0);
  EXPECT_EQ(by_name["neural"].standard_mode, 0);
  for (const auto& [name, m] : by_name) {
    EXPECT_EQ(m.properties, 0u) << name;
    EXPECT_EQ(m.standard_mode, mav::px4::standard_mode(m.custom_mode)) << name;
  }
  EXPECT_EQ(mav::enums::mav_standard_mode::kLand, 7);  // the generated header agrees with the spec
}

// What QGroundControl asks a PX4 vehicle on connection (its InitialConnectStateMachine): the autopilot's
// version and capabilities (two ways), the protocol version (unanswered, it falls back to MAVLink 1), the
// modes (AVAILABLE_MODES_MONITOR says when to ask again), and the mission, fence and rally lists.
TEST(Link, AnswersWhatAGroundStationAsksOnConnection) {
  Gcs g;
  g.run(0.1);
  for (uint16_t cmd : {uint16_t{512}, uint16_t{520}}) {  // REQUEST_MESSAGE 148, REQUEST_AUTOPILOT_CAPABILITIES
    g.command(cmd, cmd == 512 ? 148 : 1);
    EXPECT_EQ(g.ack(cmd).result, 0) << cmd;
    const auto v = g.last<mav::msg::AutopilotVersion>();
    EXPECT_EQ(v.capabilities & 8192, 8192u) << "MAVLINK2";
    EXPECT_EQ(v.capabilities & 2, 2u) << "PARAM_FLOAT";
    EXPECT_EQ(v.capabilities & 16, 16u) << "PARAM_ENCODE_BYTEWISE (int32 parameters as PX4)";
    EXPECT_EQ(v.capabilities & 1, 0u) << "no MISSION_FLOAT: no missions";
    EXPECT_EQ(v.flight_sw_version >> 24, 1u);
    EXPECT_NE(v.uid, 0u);
  }
  for (uint16_t cmd : {uint16_t{512}, uint16_t{519}}) {  // REQUEST_MESSAGE 300, REQUEST_PROTOCOL_VERSION
    g.command(cmd, cmd == 512 ? 300 : 1);
    EXPECT_EQ(g.ack(cmd).result, 0) << cmd;
    const auto v = g.last<mav::msg::ProtocolVersion>();
    EXPECT_EQ(v.version, 200);
    EXPECT_EQ(v.max_version, 200);
  }
  g.frames.clear();
  g.run(1.05);
  const auto monitor = g.all<mav::msg::AvailableModesMonitor>();
  ASSERT_FALSE(monitor.empty());
  EXPECT_NE(monitor.back().seq, 0) << "modes were added: the sequence moved from its start";
  g.command(512, 437);
  EXPECT_EQ(g.ack(512).result, 0);
  EXPECT_EQ(g.last<mav::msg::AvailableModesMonitor>().seq, monitor.back().seq);
  for (uint8_t type : {0, 1, 2}) {  // mission, fence, rally
    mav::msg::MissionRequestList r;
    r.target_system = 1;
    r.target_component = 1;
    r.mission_type = type;
    g.send(r);
    g.frames.clear();
    g.run(0.05);
    const auto counts = g.all<mav::msg::MissionCount>();
    ASSERT_EQ(counts.size(), 1u) << int(type);
    EXPECT_EQ(counts[0].count, 0);
    EXPECT_EQ(counts[0].mission_type, type);
    EXPECT_EQ(counts[0].target_system, Gcs::kSys);
    EXPECT_EQ(counts[0].target_component, Gcs::kComp);
  }
}

TEST(Link, ParameterProtocolServesTheStore) {
  Gcs g;
  const auto& p = g.sim->params();
  ASSERT_GT(p.count(), 50);
  g.send(mav::msg::ParamRequestList{1, 1});
  g.frames.clear();
  g.run(0.2);
  const auto values = g.all<mav::msg::ParamValue>();
  ASSERT_EQ(int(values.size()), p.count());
  std::set<std::string> names;
  for (const auto& v : values) {
    const std::string name(v.param_id, strnlen(v.param_id, 16));
    names.insert(name);
    EXPECT_EQ(v.param_count, p.count());
    const int i = p.find(name.c_str());
    ASSERT_EQ(i, v.param_index) << name;
    if (v.param_type == 6) {
      int32_t x;
      std::memcpy(&x, &v.param_value, 4);
      EXPECT_EQ(x, p.get_int(i)) << name;
    } else {
      EXPECT_EQ(v.param_value, p.get(i)) << name;
    }
  }
  EXPECT_EQ(int(names.size()), p.count());
  EXPECT_EQ(names.count("NN_MAX_TILT"), 1u);
  // Set and read back; a refused value leaves the store as it was and says why.
  mav::msg::ParamSet s{};
  s.target_system = 1, s.target_component = 1, s.param_type = 9;
  std::strncpy(s.param_id, "MIS_TAKEOFF_ALT", 16);
  s.param_value = 3.25f;
  g.send(s);
  g.frames.clear();
  g.run(0.01);
  EXPECT_EQ(p.get(p.find("MIS_TAKEOFF_ALT")), 3.25f);
  EXPECT_EQ(g.last<mav::msg::ParamValue>().param_value, 3.25f);
  s.param_value = 1000.f;
  g.send(s);
  g.frames.clear();
  g.run(0.01);
  EXPECT_EQ(p.get(p.find("MIS_TAKEOFF_ALT")), 3.25f);
  EXPECT_EQ(g.last<mav::msg::ParamValue>().param_value, 3.25f);
  ASSERT_FALSE(g.texts().empty());
  EXPECT_NE(g.texts().back().find("MIS_TAKEOFF_ALT"), std::string::npos);
  mav::msg::ParamRequestRead r{};
  r.target_system = 1, r.target_component = 1, r.param_index = -1;
  std::strncpy(r.param_id, "NN_MAX_TILT", 16);
  g.send(r);
  g.frames.clear();
  g.run(0.01);
  EXPECT_EQ(std::string(g.last<mav::msg::ParamValue>().param_id), "NN_MAX_TILT");
}

TEST(Link, SetpointsOnlyInOffboardOrExternalModes) {
  Gcs g;
  g.arm_and_take_off();
  mav::msg::SetPositionTargetLocalNed s{};
  s.target_system = 1, s.target_component = 1, s.coordinate_frame = 1;
  s.type_mask = 0x0DF8;  // position only (velocity, acceleration, yaw rate ignored), yaw given
  s.x = 1.0f, s.y = 0.f, s.z = -1.5f, s.yaw = 0.f;
  g.send(s);
  g.run(0.01);
  EXPECT_EQ(g.link->stats().setpoints_in, 0u);  // position mode: ignored
  EXPECT_EQ(g.link->stats().setpoints_ignored, 1u);
  g.command(176, 1, 6, 0);
  EXPECT_EQ(g.ack(176).result, 0);
  for (int i = 0; i < 100; ++i) {  // 20 Hz for 5 s
    g.send(s);
    g.run(0.05);
  }
  EXPECT_EQ(g.sim->commander().current_mode(), Commander::kOffboardMode);
  EXPECT_EQ(g.link->stats().setpoints_in, 100u);
  EXPECT_EQ(g.sim->topics().trajectory_setpoint.latest().position[0], 1.0f);
  EXPECT_TRUE(std::isnan(g.sim->topics().trajectory_setpoint.latest().velocity[0]));
  EXPECT_NEAR(g.sim->vehicle().state().position.x(), 1.0, 0.05);
}

TEST(Link, GarbageChangesNothing) {
  Gcs g;
  std::mt19937 rng(7);
  g.run(0.5);
  for (int i = 0; i < 200; ++i) {
    std::vector<uint8_t> d(1 + rng() % 300);
    for (auto& b : d) b = static_cast<uint8_t>(rng());
    if (i % 3 == 0) d[0] = 0xFD;  // frame-like starts
    g.stream.in.push_back(d);
    g.run(0.002);
  }
  EXPECT_EQ(g.link->stats().frames_in, 0u);
  EXPECT_EQ(g.link->stats().commands_in, 0u);
  EXPECT_FALSE(g.sim->commander().armed());
  EXPECT_EQ(g.sim->topics().vehicle_command.generation(), 0u);
  // And the link still understands the next real command.
  g.command(400, 1);
  EXPECT_EQ(g.ack(400).result, 0);
}

// The same flight twice, once with 200 random datagrams arriving during the takeoff: the vehicle's
// trajectory and modes are identical to the last bit.
TEST(Link, GarbageDuringAFlightLeavesItTheSame) {
  const auto fly = [](bool garbage) {
    Gcs g;
    std::mt19937 rng(11);
    std::vector<double> track;
    g.run(0.5);
    g.command(400, 1);
    g.run(0.05);
    g.command(22, 0, 0, 0, 490.f);
    for (int i = 0; i < 400; ++i) {
      if (garbage && i >= 50 && i < 250) {
        std::vector<uint8_t> d(1 + rng() % 280);
        for (auto& b : d) b = static_cast<uint8_t>(rng());
        if (i % 2) d[0] = 0xFD;
        g.stream.in.push_back(d);
      }
      g.run(0.01);
      const auto& st = g.sim->vehicle().state();
      track.insert(track.end(),
                   {st.position.x(), st.position.y(), st.position.z(), double(g.sim->commander().current_mode())});
    }
    EXPECT_EQ(g.link->stats().frames_in, 2u);  // the two commands, nothing from the garbage
    if (garbage) {
      EXPECT_GT(g.link->parser_stats().bytes_dropped, 20000u);  // it did arrive
    }
    EXPECT_GT(-g.sim->vehicle().state().position.z(), 1.8);
    return track;
  };
  const auto clean = fly(false), noisy = fly(true);
  ASSERT_EQ(clean.size(), noisy.size());
  for (size_t i = 0; i < clean.size(); ++i) ASSERT_EQ(clean[i], noisy[i]) << "sample " << i;
}

// The neural mode flies the setpoints that come over the link, holds the last one when they pause,
// and the link switches to position mode once none came for COM_OF_LOSS_T.
TEST(Link, NeuralModeTakesSetpointsAndFailsOverWhenTheyStop) {
  Gcs g;
  g.arm_and_take_off();
  g.command(176, 1, 4, 11);
  ASSERT_EQ(g.ack(176).result, 0);
  mav::msg::SetPositionTargetLocalNed s{};
  s.target_system = 1, s.target_component = 1, s.coordinate_frame = 1;
  s.type_mask = 0x0DF8;
  const auto st = g.sim->vehicle().state();  // at entry
  s.x = float(st.position.x()) + 1.f, s.y = float(st.position.y()), s.z = float(st.position.z()), s.yaw = 0.f;
  s.type_mask = 0x0DFF;  // position ignored: the neural mode needs one
  g.send(s);
  g.run(0.01);
  EXPECT_EQ(g.link->stats().setpoints_in, 0u);
  s.type_mask = 0x0DF8;
  for (int i = 0; i < 60; ++i) {  // 20 Hz for 3 s
    g.send(s);
    g.run(0.05);
  }
  EXPECT_EQ(g.link->stats().setpoints_in, 60u);
  g.run(0.5);  // 0.5 s without setpoints: held
  EXPECT_EQ(g.sim->commander().mode(g.sim->commander().current_mode()).name(), std::string("neural"));
  EXPECT_NEAR(g.sim->vehicle().state().position.x(), s.x, 0.1);
  g.frames.clear();
  g.run(1.0);
  EXPECT_EQ(g.sim->commander().current_mode(), Commander::kPositionMode);
  bool said = false;
  for (const auto& t : g.texts()) said = said || t.find("Setpoints over MAVLink lost") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_TRUE(g.all<mav::msg::CommandAck>().empty());  // its own switch is not acknowledged to anyone
}

}  // namespace

namespace {
// One FTP request through the link; the response's payload fields.
nnfc::mavlink::ftp::Packet ftp_request(Gcs& g, nnfc::mavlink::ftp::Packet q) {
  static uint16_t seq = 0;
  q.seq = seq++;
  mav::msg::FileTransferProtocol m;
  m.target_system = 1;
  m.target_component = 1;
  q.encode(m.payload);
  g.send(m);
  g.frames.clear();
  g.run(0.01);
  const auto r = g.all<mav::msg::FileTransferProtocol>();
  EXPECT_EQ(r.size(), 1u);
  return r.empty() ? nnfc::mavlink::ftp::Packet{} : nnfc::mavlink::ftp::Packet::decode(r.back().payload);
}
void ftp_upload(Gcs& g, const std::string& name, const std::vector<uint8_t>& bytes) {
  namespace ftp = nnfc::mavlink::ftp;
  ftp::Packet open;
  open.opcode = ftp::kOpCreateFile;
  open.size = static_cast<uint8_t>(name.size());
  std::memcpy(open.data, name.data(), name.size());
  const auto o = ftp_request(g, open);
  ASSERT_EQ(o.opcode, ftp::kOpAck);
  for (size_t off = 0; off < bytes.size(); off += ftp::kMaxData) {
    ftp::Packet w;
    w.opcode = ftp::kOpWriteFile;
    w.session = o.session;
    w.offset = static_cast<uint32_t>(off);
    w.size = static_cast<uint8_t>(std::min(ftp::kMaxData, bytes.size() - off));
    std::memcpy(w.data, bytes.data() + off, w.size);
    ASSERT_EQ(ftp_request(g, w).opcode, ftp::kOpAck) << off;
  }
  ftp::Packet t;
  t.opcode = ftp::kOpTerminateSession;
  t.session = o.session;
  ASSERT_EQ(ftp_request(g, t).opcode, ftp::kOpAck);
}
}  // namespace

// A policy uploaded by FTP is verified and flown after MAV_CMD_USER_1; a corrupted one is refused with
// the reason and the policy flying stays.
TEST(Link, UploadedPolicyIsVerifiedAndSwitchedTo) {
  Gcs g;
  std::shared_ptr<nnfc::neural_control::NeuralSitl> neural;
  for (const auto& p : g.prepared)
    if (p.flight_mode == "neural") neural = std::static_pointer_cast<nnfc::neural_control::NeuralSitl>(p.resources);
  ASSERT_TRUE(neural);
  using Upload = mav::NeuralPolicyUpload<64 * 1024>;
  auto upload = std::make_unique<Upload>(*neural->module, nullptr);
  g.run(0.1);
  g.command(31010);
  EXPECT_EQ(g.ack(31010).result, 3) << "no policy target yet: unsupported";
  g.link->set_policy_target(upload.get());
  g.command(512, 148);
  EXPECT_EQ(g.ack(512).result, 0);
  EXPECT_EQ(g.last<mav::msg::AutopilotVersion>().capabilities & 32, 32u) << "FTP";
  g.command(31010);
  EXPECT_EQ(g.ack(31010).result, 2);
  EXPECT_EQ(g.texts().back(), "policy switch refused: no file uploaded");

  std::ifstream in(source("models/x500_ppo.tflite"), std::ios::binary);
  const std::vector<uint8_t> good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(good.size(), 1000u);
  const nnfc::nn::ModelBase* before = &neural->module->model();
  ftp_upload(g, "/policy.tflite", good);
  g.command(31010);
  EXPECT_EQ(g.ack(31010).result, 0);
  EXPECT_NE(&neural->module->model(), before) << "the uploaded policy's tables";
  EXPECT_TRUE(neural->module->model_ok());
  EXPECT_EQ(g.texts().back().rfind("policy switched: policy.tflite, sha256 ", 0), 0u) << g.texts().back();

  auto bad = good;
  bad[good.size() / 2] ^= 0xFF;  // somewhere in the weights or the graph
  std::memcpy(bad.data() + 4, "XXXX", 4);
  const nnfc::nn::ModelBase* flying = &neural->module->model();
  ftp_upload(g, "/corrupt.tflite", bad);
  g.command(31010);
  EXPECT_EQ(g.ack(31010).result, 2);
  EXPECT_EQ(g.texts().back().rfind("policy switch refused: corrupt.tflite: file identifier", 0), 0u)
      << g.texts().back();
  EXPECT_EQ(&neural->module->model(), flying) << "the old policy stays";
  EXPECT_TRUE(neural->module->model_ok());

  // Too big for the slot: WriteFile NAKed (ENOSPC) and one STATUSTEXT saying why.
  {
    namespace ftp = nnfc::mavlink::ftp;
    ftp::Packet open;
    open.opcode = ftp::kOpCreateFile;
    open.size = 11;
    std::memcpy(open.data, "/big.tflite", 11);
    const auto o = ftp_request(g, open);
    ASSERT_EQ(o.opcode, ftp::kOpAck);
    ftp::Packet w;
    w.opcode = ftp::kOpWriteFile;
    w.session = o.session;
    w.offset = 64 * 1024 - 100;
    w.size = 200;
    const auto r = ftp_request(g, w);
    EXPECT_EQ(r.opcode, ftp::kOpNak);
    EXPECT_EQ(r.data[0], ftp::kErrFailErrno);
    const auto texts = g.texts();
    ASSERT_EQ(texts.size(), 1u) << "one STATUSTEXT with the NAK";
    EXPECT_EQ(texts[0], "FTP upload refused: the file does not fit the upload slot (65536 bytes)");
    ftp::Packet t;
    t.opcode = ftp::kOpResetSessions;
    ftp_request(g, t);
  }

  // It flies: into the neural mode and holding.
  g.arm_and_take_off();
  g.command(176, 1, 4, 11);
  EXPECT_EQ(g.ack(176).result, 0);
  g.run(2.0);
  EXPECT_EQ(g.heartbeat_mode(), kNeural);
  g.command(31010);
  EXPECT_EQ(g.ack(31010).result, 2) << "no switch while the neural mode flies";
}

// ---- MAVLink 2 signing (firmware/modules/mavlink/signing.h) ----

namespace {

std::array<uint8_t, 32> signing_key(uint8_t seed) {
  std::array<uint8_t, 32> k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(seed + 17 * i);
  return k;
}

TEST(LinkSigning, SignedCommandsAcceptedUnsignedWrongKeyAndReplayRefused) {
  Gcs g;
  const auto key = signing_key(1), wrong = signing_key(2);
  g.link->set_signing_key(key.data());
  mav::Signing verify, sign, sign_wrong;  // the ground station's side
  verify.set_key(key.data());
  sign.set_key(key.data());
  sign.set_link_id(7);
  sign_wrong.set_key(wrong.data());
  g.rx.set_signing(&verify);
  // Telemetry flows, every frame signed with the key, timestamps rising.
  g.frames.clear();
  g.run(1.1);
  ASSERT_FALSE(g.all<mav::msg::Heartbeat>().empty());
  ASSERT_FALSE(g.all<mav::msg::AttitudeQuaternion>().empty());
  uint64_t last_ts = 0;
  for (const auto& f : g.frames) {
    ASSERT_EQ(f.signature_check, mav::SignatureCheck::kValid) << f.msgid;
    uint64_t ts = 0;
    for (int i = 6; i >= 1; --i) ts = ts << 8 | f.signature[i];
    EXPECT_GT(ts, last_ts);
    last_ts = ts;
  }
  // Unsigned: refused, each time with an ack and a STATUSTEXT.
  g.command(400, 1);
  g.command(400, 1);
  EXPECT_EQ(g.ack(400).result, 2);
  EXPECT_FALSE(g.sim->commander().armed());
  EXPECT_EQ(g.texts(), std::vector<std::string>(2, "COMMAND_LONG refused: unsigned"));
  EXPECT_EQ(g.all<mav::msg::CommandAck>().size(), 2u);
  g.run(1.0);
  // Another key: refused.
  g.signer = &sign_wrong;
  g.command(400, 1);
  EXPECT_EQ(g.ack(400).result, 2);
  EXPECT_FALSE(g.sim->commander().armed());
  EXPECT_EQ(g.texts().back(), "COMMAND_LONG refused: wrong signature");
  {  // COMMAND_INT the same way
    mav::msg::CommandInt c;
    c.command = 400;
    c.target_system = 1;
    c.target_component = 1;
    c.param1 = 1;
    g.send(c);
    EXPECT_EQ(g.ack(400).result, 2);
    EXPECT_FALSE(g.sim->commander().armed());
    EXPECT_EQ(g.texts().back(), "COMMAND_INT refused: wrong signature");
  }
  // The key: accepted. Keep the signed arm to replay it.
  g.signer = &sign;
  g.command(400, 1);
  const std::vector<uint8_t> signed_arm = g.stream.in.back();
  EXPECT_EQ(g.ack(400).result, 0);
  EXPECT_TRUE(g.sim->commander().armed());
  g.command(400, 0);
  EXPECT_EQ(g.ack(400).result, 0);
  EXPECT_FALSE(g.sim->commander().armed());
  g.run(1.0);
  g.stream.in.push_back(signed_arm);  // the same frame again: its timestamp is used
  EXPECT_EQ(g.ack(400).result, 2);
  EXPECT_FALSE(g.sim->commander().armed());
  EXPECT_EQ(g.texts().back(), "COMMAND_LONG refused: replayed or old timestamp");
  EXPECT_EQ(g.link->stats().unsigned_refused, 5u);
}

TEST(LinkSigning, ParameterWritesAndFtpNeedTheKey) {
  Gcs g;
  const auto key = signing_key(3);
  g.link->set_signing_key(key.data());
  mav::Signing sign;
  sign.set_key(key.data());
  g.run(0.5);
  const int index = g.sim->params().find("MIS_TAKEOFF_ALT");
  ASSERT_GE(index, 0);
  const float before = g.sim->params().get(index);
  mav::msg::ParamSet s;
  s.target_system = 1;
  s.target_component = 1;
  std::memcpy(s.param_id, "MIS_TAKEOFF_ALT", 15);
  s.param_value = before + 1;
  s.param_type = 9;
  g.send(s);
  g.frames.clear();
  g.run(0.05);
  EXPECT_EQ(g.sim->params().get(index), before);
  EXPECT_TRUE(g.all<mav::msg::ParamValue>().empty());
  EXPECT_EQ(g.texts().back(), "PARAM_SET refused: unsigned");
  mav::msg::FileTransferProtocol f;
  f.target_system = 1;
  f.target_component = 1;
  f.payload[3] = 1;  // ResetSessions... any opcode: the server never sees it
  g.send(f);
  g.frames.clear();
  g.run(0.05);
  EXPECT_TRUE(g.all<mav::msg::FileTransferProtocol>().empty());
  EXPECT_EQ(g.texts(), std::vector<std::string>{"FTP refused: unsigned"});  // right after the PARAM_SET's
  EXPECT_EQ(g.link->stats().unsigned_refused, 2u);
  g.signer = &sign;
  g.send(s);
  g.frames.clear();
  g.run(0.05);
  EXPECT_FLOAT_EQ(g.sim->params().get(index), before + 1);
  EXPECT_EQ(g.all<mav::msg::ParamValue>().size(), 1u);
  g.send(f);
  g.frames.clear();
  g.run(0.05);
  EXPECT_EQ(g.all<mav::msg::FileTransferProtocol>().size(), 1u);
  EXPECT_EQ(g.link->stats().unsigned_refused, 2u);
}

// Every refused frame gets its STATUSTEXT (no answer at all leaves a ground station guessing), up to a
// flood limit: a burst of 10, then 10 a second.
TEST(LinkSigning, EveryRefusalSaysSoUpToAFloodLimit) {
  Gcs g;
  const auto key = signing_key(4);
  g.link->set_signing_key(key.data());
  g.run(0.5);
  mav::msg::ParamSet s;
  s.target_system = 1;
  s.target_component = 1;
  std::memcpy(s.param_id, "MIS_TAKEOFF_ALT", 15);
  s.param_type = 9;
  for (int i = 0; i < 3; ++i) {  // one at a time: each answered
    g.send(s);
    g.frames.clear();
    g.run(0.02);
    EXPECT_EQ(g.texts(), std::vector<std::string>{"PARAM_SET refused: unsigned"}) << i;
  }
  g.run(2.0);
  for (int i = 0; i < 25; ++i) g.send(s);  // a flood in one go
  g.frames.clear();
  g.run(0.02);
  EXPECT_EQ(g.texts().size(), 10u);
  EXPECT_EQ(g.link->stats().refusal_texts_dropped, 15u);
  g.run(1.0);
  for (int i = 0; i < 25; ++i) g.send(s);  // a second later: 10 more
  g.frames.clear();
  g.run(0.02);
  EXPECT_EQ(g.texts().size(), 10u);
  EXPECT_EQ(g.link->stats().unsigned_refused, 53u);
}

TEST(LinkSigning, SetupSigningOnlyUnsignedWithoutKeyOrSignedWithTheKey) {
  Gcs g;
  g.run(0.5);
  const auto key = signing_key(5), other = signing_key(6);
  mav::msg::SetupSigning s;
  s.target_system = 1;
  s.target_component = 1;
  std::memcpy(s.secret_key, key.data(), 32);
  s.initial_timestamp = 5000000000ull;
  g.send(s);  // no key yet: accepted over the unsigned link
  g.frames.clear();
  g.run(0.2);
  ASSERT_TRUE(g.link->signing().enabled());
  EXPECT_TRUE(g.link->signing().key_is(key.data()));
  EXPECT_GE(g.link->signing().timestamp(), 5000000000ull);
  EXPECT_EQ(g.texts().front(), "MAVLink signing on");
  std::memcpy(s.secret_key, other.data(), 32);
  g.send(s);  // unsigned, with a key set: refused
  g.run(0.2);
  EXPECT_TRUE(g.link->signing().key_is(key.data()));
  mav::Signing sign;
  sign.set_key(key.data());
  sign.advance(5000000000ull);
  g.signer = &sign;
  std::memset(s.secret_key, 0, 32);
  g.send(s);  // signed with the key: all zero turns signing off
  g.frames.clear();
  g.run(0.2);
  EXPECT_FALSE(g.link->signing().enabled());
  for (const auto& f : g.frames) EXPECT_FALSE(f.is_signed);
}

TEST(LinkSigning, NewStreamOverAMinuteBehindIsRefused) {
  Gcs g;
  const auto key = signing_key(7);
  g.link->set_signing_key(key.data());
  mav::Signing now, old;
  now.set_key(key.data());
  old.set_key(key.data());
  now.advance(100000000);            // 1000 s
  old.advance(100000000 - 6000001);  // a minute and 10 us before
  g.run(0.5);
  g.signer = &now;
  g.command(400, 1);
  EXPECT_EQ(g.ack(400).result, 0);
  g.command(400, 0);
  EXPECT_EQ(g.ack(400).result, 0);
  g.signer = &old;
  g.tx = mav::Sender(Gcs::kSys, 191);  // another component: a new stream
  g.command(400, 1);
  EXPECT_EQ(g.ack(400).result, 2);
  EXPECT_FALSE(g.sim->commander().armed());
}

}  // namespace

// Two links, one vehicle (`nnfc sitl`'s ground-station and API links, link.h): each its own sequence
// numbers and stream rates (PX4's onboard mode on the API link), every reply on the link and to the
// ground station that asked, parameters, commands, setpoints and the signing key the vehicle's.
namespace {

struct ApiLink : Station {  // the second link of a Gcs's vehicle, with a second ground station on it
  explicit ApiLink(Gcs& g) : Station(mav::Sender(245, 190)) {  // MAVSDK's default system id
    mav::LinkConfig c;
    c.instance = 1;
    c.mode = mav::LinkMode::kOnboard;
    c.signing_link_id = 1;
    link = sitl::add_mavlink_link(*g.sim, stream, c);
    link->share_vehicle(*g.link);
  }
  // Both links' frames for `s` seconds: g's in g.frames, ours in frames (both cleared first).
  void run(Gcs& g, double s) {
    g.frames.clear();
    frames.clear();
    g.run(s);
    collect();
  }
  std::string texts() const {  // chunks of one text joined, texts separated by '|'
    std::string joined;
    uint16_t last_id = 0;
    for (const auto& t : all<mav::msg::Statustext>()) {
      if (!(t.id != 0 && t.id == last_id && t.chunk_seq > 0) && !joined.empty()) joined += "|";
      joined += std::string(t.text, strnlen(t.text, sizeof t.text));
      last_id = t.id;
    }
    return joined;
  }
};

template <class M>
int count(const std::vector<mav::Frame>& frames) {
  int n = 0;
  for (const auto& f : frames) n += f.is<M>();
  return n;
}

// Every frame of one link after the first follows its predecessor's sequence number.
void expect_consecutive(const std::vector<mav::Frame>& frames, const char* which) {
  ASSERT_GT(frames.size(), 10u) << which;
  for (size_t i = 1; i < frames.size(); ++i)
    ASSERT_EQ(uint8_t(frames[i - 1].seq + 1), frames[i].seq) << which << " frame " << i;
}

void set_param(Gcs& g, const char* name, float value, bool int32) {
  mav::msg::ParamSet s{};
  s.target_system = 1, s.target_component = 1, s.param_type = int32 ? 6 : 9;
  std::strncpy(s.param_id, name, 16);
  if (int32) {
    const int32_t i = static_cast<int32_t>(value);
    std::memcpy(&s.param_value, &i, 4);
  } else {
    s.param_value = value;
  }
  g.send(s);
}

TEST(LinkTwoLinks, OneVehicleTwoGroundStations) {
  Gcs g;
  ApiLink api(g);
  api.run(g, 2.0);
  // Heartbeats on both; each link numbers its own frames; the API link streams at PX4's onboard rates.
  EXPECT_GE(count<mav::msg::Heartbeat>(g.frames), 2);
  EXPECT_GE(count<mav::msg::Heartbeat>(api.frames), 2);
  expect_consecutive(g.frames, "ground-station link");
  expect_consecutive(api.frames, "API link");
  EXPECT_LE(count<mav::msg::SysStatus>(g.frames), 3);             // 1 Hz
  EXPECT_GE(count<mav::msg::SysStatus>(api.frames), 9);           // 5 Hz
  EXPECT_LE(count<mav::msg::GlobalPositionInt>(g.frames), 22);    // 10 Hz
  EXPECT_GE(count<mav::msg::GlobalPositionInt>(api.frames), 95);  // 50 Hz

  // A parameter set from the ground station is announced on the API link too (as PX4 does), a refused
  // one is not; read from the API link, the answer comes only there.
  set_param(g, "MIS_TAKEOFF_ALT", 1.75f, false);
  api.run(g, 0.02);
  ASSERT_EQ(api.all<mav::msg::ParamValue>().size(), 1u);
  EXPECT_EQ(api.all<mav::msg::ParamValue>()[0].param_value, 1.75f);
  ASSERT_EQ(g.all<mav::msg::ParamValue>().size(), 1u);  // the setter's own echo
  set_param(g, "MIS_TAKEOFF_ALT", -5.f, false);         // out of range: refused, nothing changed
  api.run(g, 0.02);
  EXPECT_TRUE(api.all<mav::msg::ParamValue>().empty());
  EXPECT_EQ(g.all<mav::msg::ParamValue>().size(), 1u);
  mav::msg::ParamRequestRead r{};
  r.target_system = 1, r.target_component = 1, r.param_index = -1;
  std::strncpy(r.param_id, "MIS_TAKEOFF_ALT", 16);
  api.send(r);
  api.run(g, 0.02);
  ASSERT_EQ(api.all<mav::msg::ParamValue>().size(), 1u);
  EXPECT_EQ(api.all<mav::msg::ParamValue>()[0].param_value, 1.75f);
  EXPECT_TRUE(g.all<mav::msg::ParamValue>().empty());

  // Commands from the API link: acknowledged there, to its ground station, not on the other link.
  api.command(400, 1);
  api.run(g, 0.05);
  ASSERT_EQ(api.all<mav::msg::CommandAck>().size(), 1u);
  EXPECT_EQ(api.all<mav::msg::CommandAck>()[0].result, 0);
  EXPECT_EQ(api.all<mav::msg::CommandAck>()[0].target_system, 245);
  EXPECT_TRUE(g.all<mav::msg::CommandAck>().empty());
  EXPECT_EQ(g.sim->topics().vehicle_command.latest().source, mav::Link::command_source(1));
  api.command(22, 0, 0, 0, 488.f + 1.5f);
  api.run(g, 0.05);
  ASSERT_TRUE(g.sim->run_until([&] { return g.sim->commander().current_mode() == Commander::kPositionMode; }, 15));
  // Offboard setpoints from the API link while the ground station watches: its heartbeat says offboard
  // and its LOCAL_POSITION_NED reaches the setpoint.
  mav::msg::SetPositionTargetLocalNed s{};
  s.target_system = 1, s.target_component = 1, s.coordinate_frame = 1, s.type_mask = 0x0DF8;
  s.x = 1.0f, s.y = 0.5f, s.z = -1.5f, s.yaw = 0.f;
  api.send(s);
  api.command(176, 1, 6, 0);
  api.run(g, 0.05);
  ASSERT_EQ(api.all<mav::msg::CommandAck>().size(), 1u);
  EXPECT_EQ(api.all<mav::msg::CommandAck>()[0].result, 0);
  for (int i = 0; i < 100; ++i) {  // 20 Hz for 5 s
    api.send(s);
    api.run(g, 0.05);
  }
  EXPECT_EQ(api.link->stats().setpoints_in, 100u);  // the first one came in position mode: ignored
  EXPECT_EQ(g.link->stats().setpoints_in, 0u);
  api.run(g, 1.1);
  EXPECT_EQ(g.last<mav::msg::Heartbeat>().custom_mode, kOffboard);
  const auto l = g.last<mav::msg::LocalPositionNed>();
  EXPECT_NEAR(l.x, 1.0, 0.05);
  EXPECT_NEAR(l.y, 0.5, 0.05);
  EXPECT_NEAR(l.z, -1.5, 0.05);

  // SETUP_SIGNING on the ground station's link: the key is the vehicle's, the API link refuses unsigned
  // commands too (and signs what it sends, with its own link id).
  const auto key = signing_key(9);
  mav::msg::SetupSigning k;
  k.target_system = 1, k.target_component = 1;
  std::memcpy(k.secret_key, key.data(), 32);
  k.initial_timestamp = 5000000000ull;
  g.send(k);
  api.run(g, 0.05);
  EXPECT_TRUE(api.link->signing().enabled());
  EXPECT_TRUE(api.link->signing().key_is(key.data()));
  api.command(21);
  api.run(g, 0.1);
  ASSERT_EQ(api.all<mav::msg::CommandAck>().size(), 1u);
  EXPECT_EQ(api.all<mav::msg::CommandAck>()[0].result, 2);
  EXPECT_NE(g.sim->commander().current_mode(), Commander::kLandMode);
  ASSERT_FALSE(api.frames.empty());
  EXPECT_TRUE(api.frames.back().is_signed);
}

// The neural mode fed from either link stays fed; when neither sends for COM_OF_LOSS_T, one switch
// (COM_OBL_RC_ACT: position by default), said on both links.
TEST(LinkTwoLinks, SetpointsFromEitherLinkFeedTheExternalMode) {
  Gcs g;
  ApiLink api(g);
  g.arm_and_take_off();
  g.command(176, 1, 4, 11);
  ASSERT_EQ(g.ack(176).result, 0);
  mav::msg::SetPositionTargetLocalNed s{};
  s.target_system = 1, s.target_component = 1, s.coordinate_frame = 1, s.type_mask = 0x0DF8;
  const auto st = g.sim->vehicle().state();
  s.x = float(st.position.x()), s.y = float(st.position.y()), s.z = float(st.position.z()), s.yaw = 0.f;
  for (int i = 0; i < 30; ++i) {  // the API link for 1.5 s, then the ground station's for 1.5 s
    api.send(s);
    api.run(g, 0.05);
  }
  for (int i = 0; i < 30; ++i) {
    g.send(s);
    api.run(g, 0.05);
  }
  EXPECT_EQ(g.sim->commander().mode(g.sim->commander().current_mode()).name(), std::string("neural"));
  int switches = 0;
  const uint32_t gen = g.sim->topics().vehicle_command.generation();
  api.run(g, 1.5);
  EXPECT_EQ(g.sim->commander().current_mode(), Commander::kPositionMode);
  switches = int(g.sim->topics().vehicle_command.generation() - gen);
  EXPECT_EQ(switches, 1);
  EXPECT_NE(api.texts().find("Setpoints over MAVLink lost (COM_OF_LOSS_T): position mode (COM_OBL_RC_ACT 0)"),
            std::string::npos)
      << api.texts();
  bool said = false;
  for (const auto& t : g.texts()) said = said || t.find("lost (COM_OF_LOSS_T): position") != std::string::npos;
  EXPECT_TRUE(said);
}

// COM_OBL_RC_ACT (PX4's numbers) chooses what follows lost setpoints, offboard and external mode alike:
// 0 position (PX4's default), 4 land; 6 and 7 (terminate, disarm) refused as out of range.
TEST(LinkOffboardLoss, ComOblRcActChoosesTheAction) {
  Gcs g;
  const auto& p = g.sim->params();
  const int act = p.find("COM_OBL_RC_ACT");
  ASSERT_GE(act, 0);
  EXPECT_EQ(p.get_int(act), 0);
  EXPECT_EQ(p.def(act).type, nnfc::core::ParamType::Int32);
  set_param(g, "COM_OBL_RC_ACT", 6, true);
  g.frames.clear();
  g.run(0.02);
  EXPECT_EQ(p.get_int(act), 0);
  ASSERT_FALSE(g.texts().empty());
  EXPECT_EQ(g.texts().back(), "PARAM_SET COM_OBL_RC_ACT: value out of range (0 .. 5)");
  set_param(g, "COM_OBL_RC_ACT", 4, true);
  g.frames.clear();
  g.run(0.02);
  ASSERT_EQ(p.get_int(act), 4);
  int32_t echoed;
  const float v = g.last<mav::msg::ParamValue>().param_value;
  std::memcpy(&echoed, &v, 4);
  EXPECT_EQ(echoed, 4);

  // Offboard (the commander's own loss check): setpoints, then none: land, not position.
  g.arm_and_take_off();
  mav::msg::SetPositionTargetLocalNed s{};
  s.target_system = 1, s.target_component = 1, s.coordinate_frame = 1, s.type_mask = 0x0DF8;
  s.x = 0.5f, s.y = 0.f, s.z = -1.5f, s.yaw = 0.f;
  g.send(s);
  g.command(176, 1, 6, 0);
  ASSERT_EQ(g.ack(176).result, 0);
  for (int i = 0; i < 40; ++i) {
    g.send(s);
    g.run(0.05);
  }
  ASSERT_EQ(g.sim->commander().current_mode(), Commander::kOffboardMode);
  g.run(1.2);
  EXPECT_EQ(g.sim->commander().current_mode(), Commander::kLandMode);
  EXPECT_TRUE(g.sim->topics().vehicle_status.latest().failsafe);

  // The external mode (the link's loss check) on a vehicle with COM_OBL_RC_ACT 4: land too.
  Gcs n;
  ASSERT_EQ(n.sim->params().set("COM_OBL_RC_ACT", 4), nnfc::core::ParamResult::Ok);
  n.arm_and_take_off();
  n.command(176, 1, 4, 11);
  ASSERT_EQ(n.ack(176).result, 0);
  const auto st = n.sim->vehicle().state();
  s.x = float(st.position.x()), s.y = float(st.position.y()), s.z = float(st.position.z());
  for (int i = 0; i < 20; ++i) {
    n.send(s);
    n.run(0.05);
  }
  n.frames.clear();
  n.run(1.5);
  EXPECT_EQ(n.sim->commander().current_mode(), Commander::kLandMode);
  bool said = false;
  for (const auto& t : n.texts())
    said = said || t == "Setpoints over MAVLink lost (COM_OF_LOSS_T): land mode (COM_OBL_RC_ACT 4)";
  EXPECT_TRUE(said);
}

}  // namespace
