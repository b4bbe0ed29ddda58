// Every generated message survives pack/unpack and a whole frame round trip; MAVLink 2 truncation of
// trailing zeros on send and zero-extension on receive.
#include <gtest/gtest.h>

#include <string>

#include "mavlink_test_util.h"

namespace nnfc::mavlink {
namespace {
using test::frame_bytes;
using test::packed;
using test::parse_all;
using test::random_message;

struct RoundTrip {
  std::mt19937_64& rng;
  int* count;
  template <class M>
  void operator()() {
    SCOPED_TRACE(M::kName);
    for (int trial = 0; trial < 20; ++trial) {
      const M m = random_message<M>(rng);
      const auto p = packed(m);
      EXPECT_EQ(packed(M::unpack(p.data(), p.size())), p);

      Parser parser;
      const FrameHeader h{static_cast<uint8_t>(trial), 42, 200, 0};
      const auto frames = parse_all(parser, frame_bytes(m, h));
      ASSERT_EQ(frames.size(), 1u);
      const Frame& f = frames[0];
      EXPECT_EQ(f.msgid, M::kId);
      EXPECT_EQ(f.seq, trial);
      EXPECT_EQ(f.sysid, 42);
      EXPECT_EQ(f.compid, 200);
      EXPECT_FALSE(f.is_signed);
      EXPECT_TRUE(f.template is<M>());
      EXPECT_EQ(packed(f.template as<M>()), p);
      EXPECT_EQ(parser.stats().frames_ok, 1u);
    }
    ++*count;
  }
};

TEST(MavlinkMessages, EveryMessageRoundTrips) {
  std::mt19937_64 rng(14);
  int count = 0;
  for_each_message_type(RoundTrip{rng, &count});
  EXPECT_EQ(count, static_cast<int>(kMessageCount));
}

TEST(MavlinkMessages, FieldsSitAtTheirWireOffsets) {
  // HEARTBEAT: custom_mode (uint32) first, then the uint8 fields, little-endian.
  msg::Heartbeat hb;
  hb.custom_mode = 0x04030201;
  hb.type = 2;
  hb.autopilot = 12;
  hb.mavlink_version = 3;
  const auto p = packed(hb);
  EXPECT_EQ(p, (std::vector<uint8_t>{1, 2, 3, 4, 2, 12, 0, 0, 3}));
  // STATUSTEXT: severity, text[50], then the extensions id (uint16) and chunk_seq.
  msg::Statustext st;
  st.severity = 6;
  st.text[0] = 'h';
  st.id = 0x0201;
  st.chunk_seq = 9;
  const auto q = packed(st);
  EXPECT_EQ(q[0], 6);
  EXPECT_EQ(q[1], 'h');
  EXPECT_EQ(q[51], 1);
  EXPECT_EQ(q[52], 2);
  EXPECT_EQ(q[53], 9);
}

TEST(MavlinkTruncation, TrailingZerosAreNotSent) {
  msg::Statustext st;
  st.severity = 4;
  std::string text = "low battery";
  for (size_t i = 0; i < text.size(); ++i) st.text[i] = text[i];
  const auto frame = frame_bytes(st);
  // 1 severity byte + 11 characters; the rest of text and the extensions are zeros.
  EXPECT_EQ(frame[1], 12);
  EXPECT_EQ(frame.size(), kHeaderLength + 12 + kChecksumLength);
}

TEST(MavlinkTruncation, AnAllZeroPayloadKeepsItsFirstByte) {
  const auto frame = frame_bytes(msg::Heartbeat{});
  EXPECT_EQ(frame[1], 1);
  EXPECT_EQ(frame.size(), kHeaderLength + 1 + kChecksumLength);
}

TEST(MavlinkTruncation, ZeroesInsideThePayloadAreSent) {
  msg::Heartbeat hb;
  hb.mavlink_version = 3;  // last byte nonzero, everything before zero
  EXPECT_EQ(frame_bytes(hb)[1], msg::Heartbeat::kMaxLength);
}

TEST(MavlinkTruncation, ReceiverZeroExtends) {
  std::mt19937_64 rng(3);
  msg::HilStateQuaternion m = random_message<msg::HilStateQuaternion>(rng);
  m.xacc = -1;  // 0xFFFF: where truncation must stop
  m.zacc = 0;   // the last fields zero: truncated on the wire, zero again after unpack
  m.yacc = 0;
  const auto frame = frame_bytes(m);
  EXPECT_EQ(frame[1], msg::HilStateQuaternion::kMaxLength - 4);
  Parser parser;
  const auto frames = parse_all(parser, frame);
  ASSERT_EQ(frames.size(), 1u);
  // The parser's buffer held earlier bytes there; zero-extension must hide them.
  for (size_t i = frames[0].length; i < kMaxPayloadLength; ++i) ASSERT_EQ(frames[0].payload[i], 0) << i;
  EXPECT_EQ(packed(frames[0].as<msg::HilStateQuaternion>()), packed(m));
}

TEST(MavlinkTruncation, UnpackOfAShortPayloadZeroExtends) {
  const uint8_t garbage_after[16] = {5, 0, 0, 0, 1, 2, 0xAA, 0xAA, 0xAA, 0xAA};
  const auto hb = msg::Heartbeat::unpack(garbage_after, 6);  // only 6 bytes belong to the message
  EXPECT_EQ(hb.custom_mode, 5u);
  EXPECT_EQ(hb.type, 1);
  EXPECT_EQ(hb.autopilot, 2);
  EXPECT_EQ(hb.base_mode, 0);
  EXPECT_EQ(hb.mavlink_version, 0);
}

TEST(MavlinkEncode, RefusesWhatDoesNotFit) {
  std::mt19937_64 rng(1);
  const auto m = random_message<msg::FileTransferProtocol>(rng);
  uint8_t out[kMaxFrameLength];
  const size_t n = encode(out, sizeof out, FrameHeader{}, m);
  ASSERT_EQ(n, kHeaderLength + msg::FileTransferProtocol::kMaxLength + kChecksumLength);
  EXPECT_EQ(encode(out, n - 1, FrameHeader{}, m), 0u);
  Sender s(1, 1);
  EXPECT_EQ(s.send(m, out, n - 1), 0u);
  EXPECT_EQ(s.next_seq(), 0);  // nothing sent, no sequence number used
  EXPECT_EQ(s.send(m, out, sizeof out), n);
  EXPECT_EQ(s.next_seq(), 1);
}

TEST(MavlinkEncode, SignatureIsAppendedAndFlagged) {
  uint8_t sig[kSignatureLength];
  for (size_t i = 0; i < kSignatureLength; ++i) sig[i] = static_cast<uint8_t>(0xF0 + i);
  msg::Heartbeat hb;
  hb.type = 2;
  uint8_t out[kMaxFrameLength];
  const size_t n = encode(out, sizeof out, FrameHeader{}, hb, sig);
  ASSERT_EQ(n, kHeaderLength + 5 + kChecksumLength + kSignatureLength);
  EXPECT_EQ(out[2], kIncompatSigned);
  Parser parser;
  std::vector<Frame> frames;
  parser.push(out, n, [&](const Frame& f) { frames.push_back(f); });
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(frames[0].is_signed);
  EXPECT_EQ(0, std::memcmp(frames[0].signature, sig, kSignatureLength));
  EXPECT_EQ(frames[0].as<msg::Heartbeat>().type, 2);
}

}  // namespace
}  // namespace nnfc::mavlink
