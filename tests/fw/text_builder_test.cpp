// core::TextBuilder, the firmware side's one bounded string builder: appends, numbers, and what it does
// when the text does not fit (cut, always NUL-terminated, never past the buffer).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "core/text_builder.h"

using nnfc::core::TextBuilder;

TEST(TextBuilder, AppendsTextAndNumbers) {
  char buf[64];
  TextBuilder t(buf, sizeof buf);
  EXPECT_STREQ(buf, "");
  t.put("tensor ").put_uint(12).put(", ").put_int(-7).put(' ').put_int(0).put(' ').put_uint(5, 3);
  EXPECT_STREQ(buf, "tensor 12, -7 0 005");
  EXPECT_EQ(t.length(), std::strlen(buf));
}

TEST(TextBuilder, ExtremeIntegers) {
  char buf[64];
  TextBuilder(buf, sizeof buf).put_int(INT64_MIN);
  EXPECT_STREQ(buf, "-9223372036854775808");
  TextBuilder(buf, sizeof buf).put_uint(UINT64_MAX);
  EXPECT_STREQ(buf, "18446744073709551615");
  TextBuilder(buf, sizeof buf).put_uint(7, 40);  // padding stops at the widest number
  EXPECT_STREQ(buf, "00000000000000000007");
}

TEST(TextBuilder, TruncatesAndStaysTerminated) {
  char buf[8];
  std::memset(buf, 'x', sizeof buf);
  TextBuilder t(buf, 6);  // the last two bytes of buf are past the builder's size: never touched
  t.put("abc").put_uint(12345).put("more");
  EXPECT_STREQ(buf, "abc12");
  EXPECT_EQ(t.length(), 5u);
  EXPECT_EQ(buf[6], 'x');
  EXPECT_EQ(buf[7], 'x');
  t.put('z');  // full: dropped
  EXPECT_STREQ(buf, "abc12");
}

TEST(TextBuilder, AtMostMaxCharsOfAFixedField) {
  const char field[4] = {'a', 'b', 'c', 'd'};  // not NUL-terminated
  char buf[16];
  TextBuilder(buf, sizeof buf).put(field, sizeof field).put("|").put("xy\0z", 9);
  EXPECT_STREQ(buf, "abcd|xy");
}

TEST(TextBuilder, NoRoomKeepsNothing) {
  char one[1] = {'x'};
  TextBuilder t1(one, 1);
  t1.put("abc").put_uint(9);
  EXPECT_EQ(one[0], '\0');
  EXPECT_EQ(t1.length(), 0u);
  char zero[1] = {'x'};
  TextBuilder(zero, 0).put("abc");
  EXPECT_EQ(zero[0], 'x');
  TextBuilder(nullptr, 16).put("abc").put_int(-1);  // no buffer: nothing written, no crash
}
