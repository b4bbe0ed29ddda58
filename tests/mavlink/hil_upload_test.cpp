// Policy uploads through the HIL module (firmware/modules/mavlink/hil.h, the Cortex-M7 HITL image's
// side of `nnfc fly --hitl --policy F`) against an in-memory ground station, with a board target that
// records what it is asked: FTP answers and the switch (STATUSTEXT before COMMAND_ACK), neither an event
// for the board, the lockstep going on after them; refusals (verification, no upload, no target).
// The verification itself is the neural module's (link_test.cpp and m7.hitl_flight fly it).
// Also COMMAND_INT on the HIL port: the COMMAND_LONG it stands for (command_int.h, as the link takes it).
#include <gtest/gtest.h>

#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "modules/mavlink/hil.h"

namespace mav = nnfc::mavlink;

namespace {

struct Loopback final : mav::ByteStream {
  std::deque<uint8_t> to_board;
  std::vector<uint8_t> from_board;
  size_t read(uint8_t* buf, size_t capacity) override {
    size_t n = 0;
    while (n < capacity && !to_board.empty()) buf[n++] = to_board.front(), to_board.pop_front();
    return n;
  }
  size_t write(const uint8_t* data, size_t size) override {
    from_board.insert(from_board.end(), data, data + size);
    return size;
  }
};

struct Target final : mav::PolicyTarget {
  static constexpr size_t kCapacity = 1024;
  alignas(16) uint8_t slot[kCapacity] = {};
  uint8_t written[kCapacity / 8] = {};
  bool accept = true;
  std::vector<uint8_t> switched_to;
  std::string name;
  mav::ftp::UploadSlot upload_slot() override { return {slot, kCapacity, written}; }
  bool switch_policy(const uint8_t* data, size_t size, const char* n, char* why, size_t why_size) override {
    name = n;
    std::snprintf(why, why_size, "%s: %s", n, accept ? "ok" : "not a policy");
    if (accept) switched_to.assign(data, data + size);
    return accept;
  }
};

struct Station {
  Loopback link;
  mav::HilPort port{link};
  mav::Sender sender{255, 190};
  mav::Parser parser;
  uint16_t seq = 0;
  std::vector<mav::Frame> frames;  // answers, in order

  template <class M>
  void send(const M& m) {
    uint8_t buf[mav::kMaxFrameLength];
    const size_t n = sender.send(m, buf, sizeof buf);
    link.to_board.insert(link.to_board.end(), buf, buf + n);
  }
  // Lets the board read everything sent; false when that gave no event.
  bool pump(mav::HilEvent* e) {
    const bool got = port.poll(e);
    for (uint8_t b : link.from_board) parser.push(b, [&](const mav::Frame& f) { frames.push_back(f); });
    link.from_board.clear();
    return got;
  }
  mav::ftp::Packet ftp(uint8_t opcode, uint8_t session, uint32_t offset, const std::string& data) {
    mav::ftp::Packet q;
    q.seq = seq++;
    q.opcode = opcode, q.session = session, q.offset = offset;
    q.size = static_cast<uint8_t>(data.size());
    std::memcpy(q.data, data.data(), data.size());
    mav::msg::FileTransferProtocol m;
    q.encode(m.payload);
    send(m);
    mav::HilEvent e;
    EXPECT_FALSE(pump(&e));  // served by the module: nothing for the board
    EXPECT_FALSE(frames.empty());
    if (frames.empty()) return {};
    const auto a = frames.back().as<mav::msg::FileTransferProtocol>();
    EXPECT_TRUE(frames.back().is<mav::msg::FileTransferProtocol>());
    return mav::ftp::Packet::decode(a.payload);
  }
  void upload(const std::string& path, const std::string& content) {
    const auto c = ftp(mav::ftp::kOpCreateFile, 0, 0, path);
    ASSERT_EQ(c.opcode, mav::ftp::kOpAck);
    ASSERT_EQ(ftp(mav::ftp::kOpWriteFile, c.session, 0, content).opcode, mav::ftp::kOpAck);
    ASSERT_EQ(ftp(mav::ftp::kOpTerminateSession, c.session, 0, "").opcode, mav::ftp::kOpAck);
  }
  // MAV_CMD_USER_1: the STATUSTEXT and the COMMAND_ACK's result, checking their order.
  int switch_policy(std::string* text) {
    frames.clear();
    mav::msg::CommandLong c;
    c.command = mav::kCmdSwitchPolicy;
    c.target_system = 1, c.target_component = 1;
    send(c);
    mav::HilEvent e;
    EXPECT_FALSE(pump(&e));
    EXPECT_EQ(frames.size(), 2u);
    if (frames.size() != 2) return -1;
    EXPECT_TRUE(frames[0].is<mav::msg::Statustext>());
    EXPECT_TRUE(frames[1].is<mav::msg::CommandAck>());
    const auto t = frames[0].as<mav::msg::Statustext>();
    *text = std::string(t.text, strnlen(t.text, sizeof t.text));
    const auto a = frames[1].as<mav::msg::CommandAck>();
    EXPECT_EQ(a.command, mav::kCmdSwitchPolicy);
    EXPECT_EQ(a.target_system, 255);
    return a.result;
  }
};

TEST(HilUpload, UploadsAndSwitchesBetweenLockstepSteps) {
  Station s;
  Target target;
  s.port.set_policy_target(&target);
  s.upload("/p.tflite", "policy bytes");
  std::string text;
  EXPECT_EQ(s.switch_policy(&text), mav::kMavResultAccepted);
  EXPECT_EQ(text, "policy switched: p.tflite: ok");
  EXPECT_EQ(std::string(target.switched_to.begin(), target.switched_to.end()), "policy bytes");
  EXPECT_EQ(s.port.stats().policy_switches, 1u);
  // The lockstep goes on: a HIL_SENSOR after it is the board's next event.
  mav::msg::HilSensor h;
  h.time_usec = 1234;
  s.send(h);
  mav::HilEvent e;
  ASSERT_TRUE(s.pump(&e));
  EXPECT_EQ(e.kind, mav::HilEvent::kSensor);
  EXPECT_EQ(e.time_usec, 1234u);
}

TEST(HilUpload, RefusalsSayWhyAndSwitchNothing) {
  Station s;
  Target target;
  s.port.set_policy_target(&target);
  std::string text;
  EXPECT_EQ(s.switch_policy(&text), mav::kMavResultDenied);  // nothing uploaded yet
  EXPECT_EQ(text, "policy switch refused: no file uploaded");
  target.accept = false;
  s.upload("/bad.tflite", "garbage");
  EXPECT_EQ(s.switch_policy(&text), mav::kMavResultDenied);
  EXPECT_EQ(text, "policy switch refused: bad.tflite: not a policy");
  EXPECT_TRUE(target.switched_to.empty());
  // A file past the slot: ENOSPC, and a STATUSTEXT before the NAK.
  const auto c = s.ftp(mav::ftp::kOpCreateFile, 0, 0, "/big.tflite");
  s.frames.clear();
  const auto w = s.ftp(mav::ftp::kOpWriteFile, c.session, Target::kCapacity - 1, "xy");
  EXPECT_EQ(w.opcode, mav::ftp::kOpNak);
  EXPECT_EQ(w.data[0], mav::ftp::kErrFailErrno);
  EXPECT_EQ(w.data[1], mav::ftp::kErrnoNoSpace);
  ASSERT_EQ(s.frames.size(), 3u);  // the text in two chunks (one id), then the NAK
  std::string said;
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(s.frames[k].is<mav::msg::Statustext>());
    const auto t = s.frames[k].as<mav::msg::Statustext>();
    EXPECT_EQ(t.chunk_seq, k);
    EXPECT_NE(t.id, 0);
    said.append(t.text, strnlen(t.text, sizeof t.text));
  }
  EXPECT_EQ(said, "FTP upload refused: the file does not fit the upload slot (1024 bytes)");
  EXPECT_TRUE(s.frames[2].is<mav::msg::FileTransferProtocol>());
  EXPECT_EQ(s.port.stats().policy_refusals, 2u);
}

TEST(HilUpload, WithoutATargetTheSwitchIsUnsupportedAndFtpProtected) {
  Station s;
  std::string text;
  EXPECT_EQ(s.switch_policy(&text), mav::kMavResultUnsupported);
  EXPECT_EQ(text, "no policy upload on this board");
  const auto c = s.ftp(mav::ftp::kOpCreateFile, 0, 0, "/p.tflite");
  EXPECT_EQ(c.opcode, mav::ftp::kOpNak);
  EXPECT_EQ(c.data[0], mav::ftp::kErrFileProtected);
}

// COMMAND_INT becomes the COMMAND_LONG it stands for, as on the link: the same event for the board (x/y in
// degrees as param5/6, z as param7), NAV_TAKEOFF's z in the frame's terms (relative: above home, param7
// z + home_alt_amsl; a local frame refused with a STATUSTEXT and COMMAND_ACK DENIED, no event), and
// MAV_CMD_USER_1 switching the policy.
TEST(HilCommands, CommandIntIsHandledAsCommandLong) {
  Station s;
  auto cmd_int = [&](uint16_t cmd, uint8_t frame, float p1, float z) {
    mav::msg::CommandInt c;
    c.command = cmd, c.frame = frame;
    c.target_system = 1, c.target_component = 1;
    c.param1 = p1, c.param2 = 2, c.param3 = 3, c.param4 = 4;
    c.x = 473977420, c.y = 85455940, c.z = z;
    s.frames.clear();
    s.send(c);
  };
  mav::HilEvent e;
  cmd_int(400, 2, 1, 0);  // arm, MAV_FRAME_MISSION
  ASSERT_TRUE(s.pump(&e));
  EXPECT_EQ(e.kind, mav::HilEvent::kCommand);
  EXPECT_EQ(e.command, 400);
  EXPECT_EQ(e.param[0], 1.f);
  EXPECT_EQ(e.param[1], 2.f);
  EXPECT_EQ(e.param[3], 4.f);
  EXPECT_FLOAT_EQ(e.param[4], 47.397742f);
  EXPECT_FLOAT_EQ(e.param[5], 8.545594f);
  EXPECT_EQ(e.source_sysid, 255);
  EXPECT_TRUE(s.frames.empty()) << "the board answers (send_ack), as for COMMAND_LONG";
  cmd_int(22, 6, 0, 2.5f);  // NAV_TAKEOFF, GLOBAL_RELATIVE_ALT_INT: 2.5 m above home
  ASSERT_TRUE(s.pump(&e));
  EXPECT_EQ(e.command, 22);
  EXPECT_FLOAT_EQ(e.param[6], 2.5f) << "home 0: the board's param7, metres above the arming point";
  cmd_int(22, 1, 0, -2.f);  // MAV_FRAME_LOCAL_NED: refused
  EXPECT_FALSE(s.pump(&e));
  ASSERT_EQ(s.frames.size(), 2u);
  ASSERT_TRUE(s.frames[0].is<mav::msg::Statustext>());
  const auto t = s.frames[0].as<mav::msg::Statustext>();
  EXPECT_EQ(std::string(t.text, strnlen(t.text, sizeof t.text)), "COMMAND_INT NAV_TAKEOFF: frame not global");
  ASSERT_TRUE(s.frames[1].is<mav::msg::CommandAck>());
  EXPECT_EQ(s.frames[1].as<mav::msg::CommandAck>().result, mav::kMavResultDenied);
  EXPECT_EQ(s.frames[1].as<mav::msg::CommandAck>().command, 22);
  // MAV_CMD_USER_1 as COMMAND_INT: the policy switch, served by the port.
  Target target;
  s.port.set_policy_target(&target);
  s.upload("/p.tflite", "policy bytes");
  cmd_int(mav::kCmdSwitchPolicy, 2, 0, 0);
  EXPECT_FALSE(s.pump(&e));
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_TRUE(s.frames[0].is<mav::msg::Statustext>());
  EXPECT_EQ(s.frames[1].as<mav::msg::CommandAck>().result, mav::kMavResultAccepted);
  EXPECT_EQ(s.port.stats().policy_switches, 1u);
  EXPECT_EQ(s.port.stats().commands_in, 4u);
  // With a home altitude: a relative z becomes AMSL, as the link's COMMAND_LONG param7.
  Loopback line;
  mav::HilPort port(line, 1, 1, 488.f);
  mav::msg::CommandInt c;
  c.command = 22, c.frame = 3, c.z = 2.5f;  // GLOBAL_RELATIVE_ALT
  c.target_system = 1, c.target_component = 1;
  uint8_t buf[mav::kMaxFrameLength];
  const size_t n = s.sender.send(c, buf, sizeof buf);
  line.to_board.insert(line.to_board.end(), buf, buf + n);
  ASSERT_TRUE(port.poll(&e));
  EXPECT_FLOAT_EQ(e.param[6], 490.5f);
}

}  // namespace
