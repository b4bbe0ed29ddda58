// The firmware ULog writer, byte for byte against the ULog spec (docs.px4.io, "ULog File Format").
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "modules/logger/ulog_writer.h"
#include "msg/topics.h"
#include "test_messages.h"

using namespace nnfc::logger;
using nnfc::test::attitude_format;
using nnfc::test::attitude_s;
using nnfc::test::padded_format;
using nnfc::test::padded_s;

namespace {

struct Message {
  char type;
  std::vector<uint8_t> payload;
};

// Splits the bytes after the 16-byte file header into messages (independent of the writer's code).
std::vector<Message> split(const uint8_t* p, size_t n) {
  std::vector<Message> out;
  size_t pos = 16;
  while (pos + 3 <= n) {
    const size_t size = p[pos] | (p[pos + 1] << 8);
    EXPECT_LE(pos + 3 + size, n) << "message crosses the end";
    out.push_back({static_cast<char>(p[pos + 2]), std::vector<uint8_t>(p + pos + 3, p + pos + 3 + size)});
    pos += 3 + size;
  }
  EXPECT_EQ(pos, n) << "trailing bytes";
  return out;
}

std::string text(const std::vector<uint8_t>& v, size_t from = 0) { return std::string(v.begin() + from, v.end()); }

struct Fixture {
  uint8_t mem[8192];
  BufferSink sink{mem, sizeof(mem)};
  UlogWriter w{sink};
  std::vector<Message> messages() { return split(mem, sink.size()); }
};

}  // namespace

TEST(UlogWriter, HeaderAndFlagBits) {
  Fixture f;
  ASSERT_EQ(f.w.header(0x0102030405060708ull), WriteStatus::Ok);
  const uint8_t expected[16] = {0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35, 0x01, 8, 7, 6, 5, 4, 3, 2, 1};
  ASSERT_GE(f.sink.size(), 16u);
  EXPECT_EQ(std::memcmp(f.mem, expected, 16), 0);
  auto m = f.messages();
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].type, 'B');
  EXPECT_EQ(m[0].payload, std::vector<uint8_t>(40, 0));  // 8 compat + 8 incompat flag bytes + 3 uint64 offsets
  EXPECT_EQ(f.w.header(0), WriteStatus::OutOfOrder);
}

TEST(UlogWriter, FormatDescribesAlignmentHolesAsPadding) {
  // padded_s: timestamp @0, flag @8, 3-byte hole, value @12, arr @16..22, 2 bytes of trailing padding.
  static_assert(sizeof(padded_s) == 24 && offsetof(padded_s, value) == 12);
  EXPECT_EQ(logged_size(padded_format), 22u);
  Fixture f;
  ASSERT_EQ(f.w.header(0), WriteStatus::Ok);
  ASSERT_EQ(f.w.format(padded_format), WriteStatus::Ok);
  auto m = f.messages();
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[1].type, 'F');
  EXPECT_EQ(text(m[1].payload),
            "padded:uint64_t timestamp;uint8_t flag;uint8_t[3] _padding0;float value;uint16_t[3] arr;");
}

TEST(UlogWriter, DataIsTheStructBytesWithoutTrailingPadding) {
  Fixture f;
  ASSERT_EQ(f.w.header(0), WriteStatus::Ok);
  ASSERT_EQ(f.w.format(padded_format), WriteStatus::Ok);
  ASSERT_EQ(f.w.add_logged(padded_format, 7, 2), WriteStatus::Ok);
  padded_s s;
  std::memset(&s, 0xAB, sizeof(s));  // holes keep whatever was there; readers skip _padding
  s.timestamp = 123456;
  s.flag = 1;
  s.value = 2.5f;
  s.arr[0] = 10, s.arr[1] = 20, s.arr[2] = 0xBEEF;
  ASSERT_EQ(f.w.data(7, &s), WriteStatus::Ok);
  auto m = f.messages();
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[2].type, 'A');
  EXPECT_EQ(m[2].payload[0], 2);  // multi id
  EXPECT_EQ(m[2].payload[1] | (m[2].payload[2] << 8), 7);
  EXPECT_EQ(text(m[2].payload, 3), "padded");
  EXPECT_EQ(m[3].type, 'D');
  ASSERT_EQ(m[3].payload.size(), 2u + 22u);
  EXPECT_EQ(m[3].payload[0] | (m[3].payload[1] << 8), 7);
  EXPECT_EQ(std::memcmp(m[3].payload.data() + 2, &s, 22), 0);
  EXPECT_EQ(m[3].payload[2 + 8], 1);      // flag
  EXPECT_EQ(m[3].payload[2 + 20], 0xEF);  // arr[2], little endian
  EXPECT_EQ(m[3].payload[2 + 21], 0xBE);
}

TEST(UlogWriter, InfoParameterStringSyncDropout) {
  Fixture f;
  ASSERT_EQ(f.w.header(0), WriteStatus::Ok);
  ASSERT_EQ(f.w.info("sys_name", "nnfc"), WriteStatus::Ok);
  ASSERT_EQ(f.w.info("ver_sw_release", static_cast<uint32_t>(0x01020304)), WriteStatus::Ok);
  ASSERT_EQ(f.w.info_multi("notes", "ab", false), WriteStatus::Ok);
  ASSERT_EQ(f.w.parameter("MPC_XY_P", 0.95f), WriteStatus::Ok);
  ASSERT_EQ(f.w.parameter("NN_MODE", static_cast<int32_t>(-3)), WriteStatus::Ok);
  ASSERT_EQ(f.w.logged_string(LogLevel::Warning, 0x1122, "low battery"), WriteStatus::Ok);
  ASSERT_EQ(f.w.sync(), WriteStatus::Ok);
  ASSERT_EQ(f.w.dropout(300), WriteStatus::Ok);
  auto m = f.messages();
  ASSERT_EQ(m.size(), 9u);
  EXPECT_EQ(m[1].type, 'I');
  EXPECT_EQ(m[1].payload[0], std::string("char[4] sys_name").size());
  EXPECT_EQ(text(m[1].payload, 1), "char[4] sys_namennfc");
  EXPECT_EQ(text(m[2].payload, 1).substr(0, 23), "uint32_t ver_sw_release");
  EXPECT_EQ(m[2].payload.back(), 0x01);
  EXPECT_EQ(m[3].type, 'M');
  EXPECT_EQ(m[3].payload[0], 0);  // not continued
  EXPECT_EQ(text(m[3].payload, 2), "char[2] notesab");
  EXPECT_EQ(m[4].type, 'P');
  EXPECT_EQ(text(m[4].payload, 1).substr(0, 14), "float MPC_XY_P");
  float pf;
  std::memcpy(&pf, m[4].payload.data() + 15, 4);
  EXPECT_EQ(pf, 0.95f);
  int32_t pi;
  std::memcpy(&pi, m[5].payload.data() + 1 + std::string("int32_t NN_MODE").size(), 4);
  EXPECT_EQ(pi, -3);
  EXPECT_EQ(m[6].type, 'L');
  EXPECT_EQ(m[6].payload[0], '4');
  EXPECT_EQ(m[6].payload[1], 0x22);
  EXPECT_EQ(m[6].payload[2], 0x11);
  EXPECT_EQ(text(m[6].payload, 9), "low battery");
  EXPECT_EQ(m[7].type, 'S');
  EXPECT_EQ(m[7].payload, (std::vector<uint8_t>{0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12}));
  EXPECT_EQ(m[8].type, 'O');
  EXPECT_EQ(m[8].payload, (std::vector<uint8_t>{300 & 0xFF, 300 >> 8}));
}

TEST(UlogWriter, RefusesWhatTheFormatForbids) {
  Fixture f;
  attitude_s a{};
  EXPECT_EQ(f.w.format(attitude_format), WriteStatus::OutOfOrder);  // before header()
  EXPECT_EQ(f.w.data(0, &a), WriteStatus::OutOfOrder);
  ASSERT_EQ(f.w.header(0), WriteStatus::Ok);
  EXPECT_EQ(f.w.add_logged(attitude_format, 0), WriteStatus::OutOfOrder);  // no format written yet
  ASSERT_EQ(f.w.format(attitude_format), WriteStatus::Ok);
  ASSERT_EQ(f.w.add_logged(attitude_format, 0), WriteStatus::Ok);
  EXPECT_EQ(f.w.add_logged(attitude_format, 0), WriteStatus::BadArgument);  // msg id taken
  EXPECT_EQ(f.w.format(padded_format), WriteStatus::OutOfOrder);            // data section started
  EXPECT_EQ(f.w.info("late", "x"), WriteStatus::OutOfOrder);
  EXPECT_EQ(f.w.data(9, &a), WriteStatus::BadArgument);          // unknown msg id
  EXPECT_EQ(f.w.parameter("P_CHANGED", 1.0f), WriteStatus::Ok);  // parameter changes are fine
  std::string big(2000, 'x');
  EXPECT_EQ(f.w.logged_string(LogLevel::Info, 1, big.c_str()), WriteStatus::TooLong);
}

TEST(UlogWriter, BadTablesAreCaughtAtCompileTime) {
  struct s2 {
    uint64_t timestamp;
    float a, b;
  };
  static constexpr Field wrong_first[] = {NNFC_MSG_FIELD(s2, a), NNFC_MSG_FIELD(s2, timestamp)};
  static constexpr Field out_of_order[] = {NNFC_MSG_FIELD(s2, timestamp), NNFC_MSG_FIELD(s2, b), NNFC_MSG_FIELD(s2, a)};
  static constexpr Field ok[] = {NNFC_MSG_FIELD(s2, timestamp), NNFC_MSG_FIELD(s2, a), NNFC_MSG_FIELD(s2, b)};
  static_assert(check_format(nnfc::core::make_format<s2>("s2", wrong_first)) == FormatError::FirstFieldNotTimestamp);
  static_assert(check_format(nnfc::core::make_format<s2>("s2", out_of_order)) == FormatError::FieldsOutOfOrder);
  static_assert(check_format(nnfc::core::make_format<s2>("bad name", ok)) == FormatError::EmptyName);
  static_assert(check_format(nnfc::core::make_format<s2>("s2", ok)) == FormatError::None);
  static_assert(ok[1].type == FieldType::Float && ok[1].offset == 8 && ok[1].count == 1);
  static_assert(nnfc::test::attitude_fields[1].count == 4);
  Fixture f;
  ASSERT_EQ(f.w.header(0), WriteStatus::Ok);
  EXPECT_EQ(f.w.format(nnfc::core::make_format<s2>("s2", out_of_order)), WriteStatus::BadFormat);
}

// A sink whose free space the test controls, as the board's RAM buffer that the SD card drains.
struct TightSink final : ByteSink {
  std::vector<uint8_t> bytes;
  size_t room = 0;
  bool write(const uint8_t* d, size_t n) override {
    if (n > room) return false;
    bytes.insert(bytes.end(), d, d + n);
    room -= n;
    return true;
  }
};

TEST(UlogWriter, FullSinkDropsWholeMessagesThenLogsTheGap) {
  TightSink sink;
  sink.room = 1 << 20;
  UlogWriter w(sink);
  ASSERT_EQ(w.header(0), WriteStatus::Ok);
  ASSERT_EQ(w.format(attitude_format), WriteStatus::Ok);
  ASSERT_EQ(w.add_logged(attitude_format, 0), WriteStatus::Ok);
  const size_t kData = 3 + 2 + 24;  // header, msg id, timestamp + 4 floats
  sink.room = kData + 10;           // room for one data message, not two
  attitude_s a{1'000'000, {1, 0, 0, 0}};
  ASSERT_EQ(w.data(0, &a), WriteStatus::Ok);
  const size_t before = sink.bytes.size();
  a.timestamp = 1'020'000;
  EXPECT_EQ(w.data(0, &a), WriteStatus::SinkFull);
  a.timestamp = 1'030'000;
  EXPECT_EQ(w.data(0, &a), WriteStatus::SinkFull);
  EXPECT_EQ(w.dropped_messages(), 2u);
  EXPECT_EQ(sink.bytes.size(), before);  // nothing half-written
  sink.room = 1 << 20;                   // drained
  a.timestamp = 1'050'000;
  ASSERT_EQ(w.data(0, &a), WriteStatus::Ok);
  auto m = split(sink.bytes.data(), sink.bytes.size());
  ASSERT_GE(m.size(), 3u);
  const Message& o = m[m.size() - 2];
  EXPECT_EQ(o.type, 'O');
  ASSERT_EQ(o.payload.size(), 2u);
  EXPECT_EQ(o.payload[0] | (o.payload[1] << 8), 30);  // from the first lost message (1.020 s) to now (1.050 s)
  EXPECT_EQ(m.back().type, 'D');
  // Only one dropout for one gap.
  a.timestamp = 1'060'000;
  ASSERT_EQ(w.data(0, &a), WriteStatus::Ok);
  EXPECT_EQ(split(sink.bytes.data(), sink.bytes.size()).back().type, 'D');
  EXPECT_EQ(split(sink.bytes.data(), sink.bytes.size()).size(), m.size() + 1);
}

// Every topic of the flight stack can be logged: its table passes the writer's check and yields a format.
TEST(UlogWriter, EveryFlightStackTopicHasALoggableFormat) {
  nnfc::msg::Topics topics;
  int n = 0;
  topics.for_each([&](nnfc::core::TopicBase& t) {
    ++n;
    EXPECT_EQ(check_format(t.format()), FormatError::None) << t.name();
    EXPECT_LE(logged_size(t.format()), t.format().struct_size) << t.name();
    Fixture f;
    ASSERT_EQ(f.w.header(0), WriteStatus::Ok);
    EXPECT_EQ(f.w.format(t.format()), WriteStatus::Ok) << t.name();
    EXPECT_EQ(f.w.add_logged(t.format(), 0), WriteStatus::Ok) << t.name();
    EXPECT_EQ(f.w.data(0, t.raw()), WriteStatus::Ok) << t.name();
  });
  EXPECT_GE(n, 7);
}
