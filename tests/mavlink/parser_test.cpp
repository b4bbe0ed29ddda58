// The parser: resynchronisation after garbage, CRC errors, unknown ids, unknown flags, sequence loss
// counting per sender, byte-at-a-time equals whole-buffer parsing.
#include <gtest/gtest.h>

#include "mavlink_test_util.h"

namespace nnfc::mavlink {
namespace {
using test::frame_bytes;
using test::packed;
using test::parse_all;
using test::random_message;

std::vector<uint8_t> heartbeat_frame(uint8_t seq, uint8_t sysid = 1, uint8_t compid = 1) {
  msg::Heartbeat hb;
  hb.custom_mode = 0x1234u + seq;
  hb.type = 2;
  hb.mavlink_version = 3;
  return frame_bytes(hb, FrameHeader{seq, sysid, compid, 0});
}

void append(std::vector<uint8_t>& a, const std::vector<uint8_t>& b) { a.insert(a.end(), b.begin(), b.end()); }

TEST(MavlinkParser, GarbageBetweenFramesLosesNoFrame) {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 200; ++round) {
    std::vector<uint8_t> stream;
    const int n_frames = 5;
    for (int i = 0; i < n_frames; ++i) {
      // Random garbage, with STX bytes and plausible headers sprinkled in, before every frame.
      const size_t n_garbage = rng() % 300;
      for (size_t g = 0; g < n_garbage; ++g) {
        const uint64_t r = rng();
        stream.push_back(r % 8 == 0 ? kStx : static_cast<uint8_t>(r >> 8));
      }
      if (round % 2) append(stream, {kStx, 3, 0, 0, 0, 1, 1, 0, 0, 0});  // a HEARTBEAT header cut short
      append(stream, heartbeat_frame(static_cast<uint8_t>(i)));
    }
    Parser p;
    const auto frames = parse_all(p, stream);
    // Garbage could in principle contain a valid frame (1 in 65536 per candidate): none with this seed.
    ASSERT_EQ(frames.size(), static_cast<size_t>(n_frames)) << "round " << round;
    for (int i = 0; i < n_frames; ++i) {
      EXPECT_EQ(frames[i].seq, i);
      EXPECT_EQ(frames[i].as<msg::Heartbeat>().custom_mode, 0x1234u + i);
    }
    EXPECT_EQ(p.stats().frames_ok, static_cast<uint32_t>(n_frames));
    EXPECT_EQ(p.stats().lost, 0u);
    EXPECT_EQ(p.stats().bytes_dropped, stream.size() - n_frames * heartbeat_frame(0).size());
  }
}

TEST(MavlinkParser, AStrayStxJustBeforeAFrameDoesNotHideIt) {
  // A lone 0xFD claims a 253-byte payload: a parser that trusted it would eat the frame behind.
  std::vector<uint8_t> stream = {kStx};
  append(stream, heartbeat_frame(0));
  append(stream, heartbeat_frame(1));
  Parser p;
  EXPECT_EQ(parse_all(p, stream).size(), 2u);
}

TEST(MavlinkParser, CorruptedFrameIsCountedAndTheNextOneParsed) {
  std::vector<uint8_t> stream = heartbeat_frame(0);
  stream[kHeaderLength + 2] ^= 0x40;  // a payload bit flipped in transit
  append(stream, heartbeat_frame(1));
  Parser p;
  const auto frames = parse_all(p, stream);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 1);
  EXPECT_EQ(p.stats().crc_errors, 1u);
  EXPECT_EQ(p.stats().frames_ok, 1u);
  EXPECT_EQ(p.stats().lost, 0u);  // counting starts with the first intact frame of a sender
}

TEST(MavlinkParser, CrcExtraIsPartOfTheChecksum) {
  // The same bytes with another message's CRC_EXTRA: a receiver with a different layout rejects them.
  msg::Heartbeat hb;
  hb.type = 1;
  uint8_t payload[msg::Heartbeat::kMaxLength];
  hb.pack(payload);
  uint8_t out[kMaxFrameLength];
  const size_t n = encode_frame(out, sizeof out, FrameHeader{}, msg::Heartbeat::kId, msg::Heartbeat::kCrcExtra + 1,
                                payload, sizeof payload);
  Parser p;
  p.push(out, n, [](const Frame&) { FAIL() << "accepted a frame with the wrong CRC_EXTRA"; });
  EXPECT_EQ(p.stats().crc_errors, 1u);
}

TEST(MavlinkParser, UnknownIdsAreCountedAndSkipped) {
  const uint8_t payload[4] = {1, 2, 3, 4};
  uint8_t out[kMaxFrameLength];
  const size_t n = encode_frame(out, sizeof out, FrameHeader{}, 12345, 0, payload, sizeof payload);
  std::vector<uint8_t> stream(out, out + n);
  append(stream, heartbeat_frame(0));
  Parser p;
  EXPECT_EQ(parse_all(p, stream).size(), 1u);
  EXPECT_EQ(p.stats().unknown_ids, 1u);
  EXPECT_EQ(p.stats().frames_ok, 1u);
}

TEST(MavlinkParser, UnknownIncompatFlagsAreDropped) {
  auto frame = heartbeat_frame(0);
  frame[2] = 0x02;  // a flag from a future version: the frame cannot be interpreted
  append(frame, heartbeat_frame(1));
  Parser p;
  const auto frames = parse_all(p, frame);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 1);
  EXPECT_EQ(p.stats().bad_flags, 1u);
}

TEST(MavlinkParser, CountsLossesPerSenderAcrossTheWrap) {
  std::vector<uint8_t> stream;
  // Sender A: 250..255, 0..3 with 253 and 1 missing (2 lost); sender B: 0, 5 (4 lost).
  for (int s : {250, 251, 252, 254, 255, 0, 2, 3}) append(stream, heartbeat_frame(static_cast<uint8_t>(s), 1, 1));
  append(stream, heartbeat_frame(0, 2, 1));
  append(stream, heartbeat_frame(5, 2, 1));
  Parser p;
  EXPECT_EQ(parse_all(p, stream).size(), 10u);
  ASSERT_NE(p.find_sender(1, 1), nullptr);
  ASSERT_NE(p.find_sender(2, 1), nullptr);
  EXPECT_EQ(p.find_sender(1, 1)->lost, 2u);
  EXPECT_EQ(p.find_sender(1, 1)->received, 8u);
  EXPECT_EQ(p.find_sender(2, 1)->lost, 4u);
  EXPECT_EQ(p.stats().lost, 6u);
  EXPECT_EQ(p.find_sender(3, 1), nullptr);
}

TEST(MavlinkParser, SenderNumbersFramesWithoutGaps) {
  Sender s(7, 9);
  Parser p;
  uint8_t out[kMaxFrameLength];
  for (int i = 0; i < 600; ++i) {
    const size_t n = s.send(msg::Heartbeat{}, out, sizeof out);
    p.push(out, n, [](const Frame&) {});
  }
  EXPECT_EQ(p.stats().frames_ok, 600u);
  EXPECT_EQ(p.stats().lost, 0u);
  EXPECT_EQ(p.find_sender(7, 9)->received, 600u);
}

TEST(MavlinkParser, MoreSendersThanSlotsAreStillReceived) {
  std::vector<uint8_t> stream;
  for (int i = 0; i < 12; ++i) append(stream, heartbeat_frame(0, static_cast<uint8_t>(i + 1)));
  Parser p;
  EXPECT_EQ(parse_all(p, stream).size(), 12u);
  EXPECT_EQ(p.sender_count(), Parser::kMaxSenders);
}

TEST(MavlinkParser, ByteAtATimeEqualsWholeBuffer) {
  std::mt19937_64 rng(11);
  std::vector<uint8_t> stream;
  for (int i = 0; i < 50; ++i) {
    append(stream, frame_bytes(random_message<msg::HilSensor>(rng), FrameHeader{static_cast<uint8_t>(i), 1, 1, 0}));
    stream.push_back(static_cast<uint8_t>(rng()));
  }
  Parser whole, bytewise;
  const auto a = parse_all(whole, stream);
  std::vector<Frame> b;
  for (uint8_t byte : stream) bytewise.push(byte, [&](const Frame& f) { b.push_back(f); });
  ASSERT_EQ(a.size(), 50u);
  ASSERT_EQ(b.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(packed(a[i].as<msg::HilSensor>()), packed(b[i].as<msg::HilSensor>()));
}

}  // namespace
}  // namespace nnfc::mavlink
