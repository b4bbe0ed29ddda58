// The instruction counter of `nnfc bench m7` (bench/m7/insn_count.h) on execution logs in QEMU's format:
// lines split anywhere between chunks, regions from the begin marker to the end marker, and blocks that
// were entered but not run (interrupt or exit request, I/O rewind under -icount) not counted.
#include <gtest/gtest.h>

#include <string>

#include "insn_count.h"

namespace nnfc::bench::m7 {
namespace {

std::string trace(uint32_t pc) {
  char b[128];
  std::snprintf(b, sizeof b, "Trace 0: 0x7f0012345600 [00800400/%08x/00000010/ff020201] fn\n", pc);
  return b;
}

TEST(InsnCount, ParsesTheProgramCounter) {
  uint32_t pc = 0;
  EXPECT_TRUE(parse_trace_line("Trace 0: 0x7fb46c03d4c0 [00800400/00000950/00000010/ff020201] main", &pc));
  EXPECT_EQ(pc, 0x950u);
  EXPECT_TRUE(parse_trace_line("Trace 0: 0x7f [00000000/0800ABcd/00000010/ff020201]", &pc));
  EXPECT_EQ(pc, 0x0800abcdu);
  EXPECT_FALSE(parse_trace_line("Stopped execution of TB chain before 0x7f [000006d4] f", &pc));
  EXPECT_FALSE(parse_trace_line("Trace 0: 0x7f [00800400/]", &pc));
  EXPECT_FALSE(parse_trace_line("Trace 0: no brackets", &pc));
}

TEST(InsnCount, RegionsFromBeginToEndInAnyChunking) {
  // 2 instructions, begin (0x100) + 3 more, end (0x200) + 1, begin + 1, end + 1: 12, regions 4 and 2.
  std::string log = trace(0x10) + trace(0x12) + trace(0x100) + trace(0x20) + trace(0x22) + trace(0x24) + trace(0x200) +
                    trace(0x30) + "Linking TBs 0x1 index 0 -> 0x2\n" + trace(0x100) + trace(0x40) + trace(0x200) +
                    trace(0x50);
  for (size_t chunk : {size_t(1), size_t(7), size_t(64), log.size()}) {
    ExecLogCounter c(0x101, 0x201);  // Thumb bit set, as symbols of Thumb functions may have
    for (size_t i = 0; i < log.size(); i += chunk) c.feed(std::string_view(log).substr(i, chunk));
    c.finish();
    EXPECT_EQ(c.total(), 12u) << chunk;
    ASSERT_EQ(c.regions().size(), 2u) << chunk;
    EXPECT_EQ(c.regions()[0], 4u);
    EXPECT_EQ(c.regions()[1], 2u);
  }
}

TEST(InsnCount, BlocksEnteredButNotRunAreNotCounted) {
  ExecLogCounter c(0x100, 0x200);
  c.feed(trace(0x100) + trace(0x6d4) + "Stopped execution of TB chain before 0x7f [000006d4] f\n" + trace(0x750) +
         trace(0x6d4) + trace(0x6e4) + "cpu_io_recompile: rewound execution of TB to 000006e4\n" + trace(0x6e4) +
         trace(0x200));
  c.finish();
  EXPECT_EQ(c.total(), 5u);  // 0x100, 0x750 (the interrupt handler), 0x6d4 and 0x6e4 once each, 0x200
  EXPECT_EQ(c.lines_not_run(), 2u);
  ASSERT_EQ(c.regions().size(), 1u);
  EXPECT_EQ(c.regions()[0], 4u);  // up to the end marker's first instruction, not counting it
}

TEST(InsnCount, ALastLineWithoutNewlineCounts) {
  ExecLogCounter c(0, 0);
  std::string t = trace(0x10);
  t.pop_back();
  c.feed(trace(0x8) + t);
  c.finish();
  EXPECT_EQ(c.total(), 2u);
  EXPECT_TRUE(c.regions().empty());
}

}  // namespace
}  // namespace nnfc::bench::m7
