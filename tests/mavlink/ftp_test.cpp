// The MAVLink FTP upload server (firmware/modules/mavlink/ftp.h) against an in-memory ground station:
// a file in order and out of order, resent requests, session reuse, a file too big for the slot, a
// request whose size runs past the payload, and the opcodes it does not serve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "modules/mavlink/ftp.h"

namespace ftp = nnfc::mavlink::ftp;

namespace {

struct Station {
  static constexpr size_t kCapacity = 4096;
  alignas(16) uint8_t data[kCapacity] = {};
  uint8_t written[(kCapacity + 7) / 8] = {};
  ftp::Server server;
  uint16_t seq = 0;

  Station() { server.set_slot({data, kCapacity, written}); }
  ftp::Packet request(ftp::Packet q) {
    q.seq = seq++;
    uint8_t in[ftp::kPayloadBytes], out[ftp::kPayloadBytes];
    q.encode(in);
    server.handle(in, out);
    const ftp::Packet r = ftp::Packet::decode(out);
    EXPECT_EQ(r.seq, static_cast<uint16_t>(q.seq + 1));
    EXPECT_EQ(r.req_opcode, q.opcode);
    return r;
  }
  ftp::Packet open(const std::string& path, uint8_t op = ftp::kOpCreateFile) {
    ftp::Packet q;
    q.opcode = op;
    q.size = static_cast<uint8_t>(path.size());
    std::memcpy(q.data, path.data(), path.size());
    return request(q);
  }
  ftp::Packet write(uint8_t session, uint32_t offset, const uint8_t* bytes, size_t n) {
    ftp::Packet q;
    q.opcode = ftp::kOpWriteFile;
    q.session = session;
    q.offset = offset;
    q.size = static_cast<uint8_t>(n);
    std::memcpy(q.data, bytes, n);
    return request(q);
  }
  ftp::Packet simple(uint8_t op, uint8_t session = 0) {
    ftp::Packet q;
    q.opcode = op;
    q.session = session;
    return request(q);
  }
};

std::vector<uint8_t> pattern(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> v(n);
  for (auto& b : v) b = static_cast<uint8_t>(rng());
  return v;
}

bool is_nak(const ftp::Packet& r, ftp::Error e) { return r.opcode == ftp::kOpNak && r.size >= 1 && r.data[0] == e; }

}  // namespace

TEST(Ftp, UploadInOrderAndOutOfOrder) {
  for (bool shuffled : {false, true}) {
    Station s;
    const auto file = pattern(1000, shuffled ? 2 : 1);
    const auto o = s.open("/policy.tflite");
    ASSERT_EQ(o.opcode, ftp::kOpAck);
    std::vector<uint32_t> offsets;
    for (uint32_t off = 0; off < file.size(); off += ftp::kMaxData) offsets.push_back(off);
    if (shuffled) std::shuffle(offsets.begin(), offsets.end(), std::mt19937(7));
    for (size_t i = 0; i < offsets.size(); ++i) {
      const uint32_t off = offsets[i];
      const size_t n = std::min(ftp::kMaxData, file.size() - off);
      EXPECT_EQ(s.write(o.session, off, file.data() + off, n).opcode, ftp::kOpAck);
      EXPECT_EQ(s.server.file(), nullptr);  // bytes still missing, or the session open
    }
    EXPECT_EQ(s.server.file(), nullptr) << "the session is still open";
    EXPECT_STREQ(s.server.missing(), "the upload's FTP session is still open");
    EXPECT_EQ(s.simple(ftp::kOpTerminateSession, o.session).opcode, ftp::kOpAck);
    ASSERT_NE(s.server.file(), nullptr);
    EXPECT_EQ(s.server.file_size(), file.size());
    EXPECT_EQ(std::memcmp(s.server.file(), file.data(), file.size()), 0);
    EXPECT_STREQ(s.server.file_name(), "policy.tflite");
  }
}

TEST(Ftp, AHoleIsNotAFile) {
  Station s;
  const auto file = pattern(600, 3);
  const auto o = s.open("/p.tflite");
  s.write(o.session, 0, file.data(), 200);
  s.write(o.session, 400, file.data() + 400, 200);  // 200..400 never written
  s.simple(ftp::kOpTerminateSession, o.session);
  EXPECT_EQ(s.server.file(), nullptr);
  EXPECT_STREQ(s.server.missing(), "the upload has bytes never written");
  // OpenFileWO continues the same file: the hole filled, it is whole.
  const auto again = s.open("/p.tflite", ftp::kOpOpenFileWO);
  ASSERT_EQ(again.opcode, ftp::kOpAck);
  s.write(again.session, 200, file.data() + 200, 200);
  s.simple(ftp::kOpTerminateSession, again.session);
  ASSERT_NE(s.server.file(), nullptr);
  EXPECT_EQ(std::memcmp(s.server.file(), file.data(), file.size()), 0);
}

TEST(Ftp, ResentRequestGetsTheSameAnswerOnce) {
  Station s;
  const auto o = s.open("/policy.tflite");
  const uint8_t a[3] = {1, 2, 3};
  ftp::Packet q;
  q.opcode = ftp::kOpWriteFile;
  q.session = o.session;
  q.size = 3;
  std::memcpy(q.data, a, 3);
  q.seq = s.seq++;
  uint8_t in[ftp::kPayloadBytes], out1[ftp::kPayloadBytes], out2[ftp::kPayloadBytes];
  q.encode(in);
  s.server.handle(in, out1);
  s.server.handle(in, out2);  // the ground station did not see the ACK
  EXPECT_EQ(std::memcmp(out1, out2, sizeof out1), 0);
  s.simple(ftp::kOpTerminateSession, o.session);
  EXPECT_EQ(s.server.file_size(), 3u);
}

TEST(Ftp, SessionsAreReusedAndChecked) {
  Station s;
  const auto o = s.open("/a.tflite");
  ASSERT_EQ(o.opcode, ftp::kOpAck);
  EXPECT_TRUE(is_nak(s.open("/b.tflite"), ftp::kErrNoSessionsAvailable));  // one session at a time
  const uint8_t b = 9;
  EXPECT_TRUE(is_nak(s.write(static_cast<uint8_t>(o.session + 1), 0, &b, 1), ftp::kErrInvalidSession));
  EXPECT_TRUE(is_nak(s.simple(ftp::kOpTerminateSession, static_cast<uint8_t>(o.session + 1)), ftp::kErrInvalidSession));
  EXPECT_EQ(s.simple(ftp::kOpResetSessions).opcode, ftp::kOpAck);
  EXPECT_FALSE(s.server.session_open());
  EXPECT_TRUE(is_nak(s.write(o.session, 0, &b, 1), ftp::kErrInvalidSession)) << "closed by ResetSessions";
  // A new session after the old one closed; CreateFile starts the file over.
  const auto o2 = s.open("/b.tflite");
  ASSERT_EQ(o2.opcode, ftp::kOpAck);
  EXPECT_NE(o2.session, o.session);
  s.write(o2.session, 0, &b, 1);
  s.simple(ftp::kOpTerminateSession, o2.session);
  EXPECT_EQ(s.server.file_size(), 1u);
  EXPECT_STREQ(s.server.file_name(), "b.tflite");
  EXPECT_TRUE(is_nak(s.open("/c.tflite", ftp::kOpOpenFileWO), ftp::kErrFileNotFound));
}

TEST(Ftp, TooBigForTheSlotIsRefused) {
  Station s;
  const auto o = s.open("/big.tflite");
  const auto chunk = pattern(ftp::kMaxData, 4);
  const auto r = s.write(o.session, Station::kCapacity - 10, chunk.data(), 20);
  ASSERT_TRUE(is_nak(r, ftp::kErrFailErrno));
  EXPECT_EQ(r.size, 2);
  EXPECT_EQ(r.data[1], ftp::kErrnoNoSpace);
  EXPECT_TRUE(is_nak(s.write(o.session, 0xFFFFFFF0u, chunk.data(), 20), ftp::kErrFailErrno)) << "no wrap-around";
  EXPECT_EQ(s.write(o.session, Station::kCapacity - 10, chunk.data(), 10).opcode, ftp::kOpAck) << "the last bytes fit";
}

TEST(Ftp, SizePastThePayloadIsInvalid) {
  Station s;
  const auto o = s.open("/policy.tflite");
  uint8_t in[ftp::kPayloadBytes] = {}, out[ftp::kPayloadBytes];
  ftp::Packet q;
  q.opcode = ftp::kOpWriteFile;
  q.session = o.session;
  q.seq = s.seq++;
  q.encode(in);
  in[4] = static_cast<uint8_t>(ftp::kMaxData + 1);  // claims one byte more than a payload holds
  s.server.handle(in, out);
  EXPECT_TRUE(is_nak(ftp::Packet::decode(out), ftp::kErrInvalidDataSize));
  EXPECT_TRUE(is_nak(s.open(""), ftp::kErrInvalidDataSize));
}

TEST(Ftp, OnlyPoliciesAndOnlyUploads) {
  Station s;
  EXPECT_TRUE(is_nak(s.open("/etc/passwd"), ftp::kErrFileProtected));
  EXPECT_TRUE(is_nak(s.open("/dir/p.tflite"), ftp::kErrFileProtected));
  EXPECT_TRUE(is_nak(s.open("/.tflite"), ftp::kErrFileProtected));
  EXPECT_TRUE(is_nak(s.open("/p.tflite", ftp::kOpOpenFileRO), ftp::kErrUnknownCommand));
  EXPECT_TRUE(is_nak(s.simple(ftp::kOpListDirectory), ftp::kErrUnknownCommand));
  EXPECT_EQ(s.simple(ftp::kOpNone).opcode, ftp::kOpAck);
  ftp::Server none;  // a build without an upload slot
  uint8_t in[ftp::kPayloadBytes] = {}, out[ftp::kPayloadBytes];
  ftp::Packet q;
  q.opcode = ftp::kOpCreateFile;
  q.size = 9;
  std::memcpy(q.data, "p.tflite", 9);
  q.size = 8;
  q.encode(in);
  none.handle(in, out);
  EXPECT_TRUE(is_nak(ftp::Packet::decode(out), ftp::kErrFileProtected));
}
