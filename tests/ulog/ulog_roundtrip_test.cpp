// Writer -> reader round trip on a flight-like log of the real flight-stack topics: everything that went
// in comes back, message by message and field by field, with the alignment holes invisible.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "sample_flight.h"
#include "ulog/ulog_reader.h"

using nnfc::ulog::Log;

TEST(UlogRoundTrip, EverythingWrittenIsReadBack) {
  const nnfc::test::SampleFlight f = nnfc::test::write_sample_flight(3.0);
  const Log log = Log::parse(f.bytes, "sample_flight.ulg");
  EXPECT_EQ(log.version(), 1);
  EXPECT_EQ(log.start_timestamp_us(), f.start_us);
  EXPECT_FALSE(log.truncated());
  EXPECT_EQ(log.unknown_message_count(), 0u);
  for (const auto& [k, v] : f.info_strings) EXPECT_EQ(log.info().at(k).as_string(), v) << k;
  EXPECT_EQ(log.info().at("ver_sw_release").as_int(), 0x01020304);
  ASSERT_EQ(log.info_multi().at("boot_console_output").size(), 2u);
  EXPECT_EQ(log.info_multi().at("boot_console_output")[1].as_string(), f.multi_pieces[1]);
  for (const auto& [k, v] : f.float_params) {
    EXPECT_TRUE(log.parameters().at(k).is_float);
    EXPECT_EQ(log.parameters().at(k).f, v) << k;
  }
  for (const auto& [k, v] : f.int_params) EXPECT_EQ(log.parameters().at(k).i, v) << k;
  ASSERT_EQ(log.parameter_changes().size(), 1u);
  EXPECT_EQ(log.parameter_changes()[0].name, f.changed_param);
  EXPECT_EQ(log.parameter_changes()[0].value.i, f.changed_value);
  ASSERT_EQ(log.dropouts().size(), 1u);
  EXPECT_EQ(log.dropouts()[0].duration_ms, 15);
  EXPECT_EQ(log.sync_count(), 3u);  // at 0, 1 and 2 s
  ASSERT_EQ(log.logged_strings().size(), f.strings.size());
  for (size_t i = 0; i < f.strings.size(); ++i) {
    EXPECT_EQ(log.logged_strings()[i].level, f.strings[i].level);
    EXPECT_EQ(log.logged_strings()[i].timestamp_us, f.strings[i].timestamp);
    EXPECT_EQ(log.logged_strings()[i].text, f.strings[i].text);
  }

  ASSERT_EQ(log.topics().size(), f.topics.size());
  size_t total = 0;
  for (const auto& t : f.topics) {
    const auto& rt = log.topic(t.format->name, t.multi_id);
    EXPECT_EQ(rt.msg_id(), t.msg_id);
    ASSERT_EQ(rt.size(), t.messages.size()) << t.format->name;
    ASSERT_GT(rt.size(), 0u) << t.format->name;
    total += rt.size();
    for (const auto& leaf : rt.leaves()) EXPECT_EQ(leaf.path.find("_padding"), std::string::npos);
    for (size_t i = 0; i < t.messages.size(); ++i) {
      const uint8_t* m = t.messages[i].data();
      for (uint16_t fi = 0; fi < t.format->field_count; ++fi) {
        const auto& fd = t.format->fields[fi];
        if (fd.type == nnfc::core::FieldType::Char && fd.count > 1) {
          const std::string want(reinterpret_cast<const char*>(m + fd.offset),
                                 strnlen(reinterpret_cast<const char*>(m + fd.offset), fd.count));
          EXPECT_EQ(rt.string_value(i, rt.leaf(fd.name)), want);
          continue;
        }
        for (uint32_t e = 0; e < fd.count; ++e) {
          const std::string path = fd.count > 1 ? std::string(fd.name) + "[" + std::to_string(e) + "]" : fd.name;
          const double want = nnfc::test::field_value(fd, m, e);
          const double got = rt.value(i, rt.leaf(path));
          if (std::isnan(want))
            EXPECT_TRUE(std::isnan(got)) << t.format->name << "." << path;
          else
            ASSERT_EQ(got, want) << t.format->name << "." << path << " #" << i;
        }
      }
    }
  }
  EXPECT_EQ(log.data_message_count(), total);
  // The neural segment is visible the way nnfc plot finds it.
  const auto& st = log.topic("vehicle_status");
  size_t neural = 0;
  for (size_t i = 0; i < st.size(); ++i) neural += st.string_value(i, st.leaf("nav_state_name")) == "neural";
  EXPECT_GT(neural, 0u);
  EXPECT_LT(neural, st.size());
}
