// The map-file size parser behind `nnfc bench m7` (bench/m7/map_sizes.h) on a small GNU ld map with
// the shapes real maps have: wrapped and one-line input sections, fill, merged string sections that
// overlap, .data counted in flash and RAM, the discarded-sections part that must be ignored.
#include <gtest/gtest.h>

#include <sstream>

#include "map_sizes.h"

namespace m7 = nnfc::bench::m7;

namespace {
const char* kMap = R"(Archive member included to satisfy reference by file (symbol)

Discarded input sections

 .text.unused   0x00000000       0x40 libnnfc_nn.a(model.cpp.obj)

Memory Configuration

Name             Origin             Length             Attributes
FLASH            0x08000000         0x00200000         xr

Linker script and memory map

LOAD startup.cpp.obj

.isr_vector     0x08000000       0x40
 *(.isr_vector)
 .isr_vector    0x08000000       0x40 board/startup.cpp.obj
                0x08000000                nnfc_m7_vectors

.text           0x08000040      0x130
 *(.text .text.*)
 .text._ZN4nnfc2nn5Model4openEPKvjPNS0_5ErrorE
                0x08000040      0x100 lib/libnnfc_nn_m7.a(model.cpp.obj)
                0x08000040                nnfc::nn::Model::open()
 *fill*         0x08000140        0x4 
 .rodata.a.str1.1
                0x08000144       0x10 lib/libnnfc_nn_m7.a(model.cpp.obj)
 .rodata.b.str1.1
                0x08000144        0x8 lib/libnnfc_nn_m7.a(names.cpp.obj)
 .rodata.w      0x08000154       0x1c bench/embedded/px4.cpp.obj

.data           0x20000000        0x8 load address 0x08000170
                0x20000000                        _sdata = .
 .data.x        0x20000000        0x8 bench/main.cpp.obj

.bss            0x20000010      0x180
 .bss.nnfc_policy_arena
                0x20000010      0x180 bench/main.cpp.obj

.stack          0x20000190      0x400
                0x20000190                        _sstack = .
 *fill*         0x20000190      0x400 
)";

std::string classify(const m7::InputSection& s) {
  if (s.name == ".bss.nnfc_policy_arena") return "arena";
  if (s.output == ".stack") return "stack";
  if (s.file.find("embedded") != std::string::npos) return "weights";
  if (s.file.find("libnnfc_nn") != std::string::npos) return "engine";
  return "other";
}
}  // namespace

TEST(MapSizes, ParsesSectionsOfTheMemoryMapOnly) {
  std::istringstream in(kMap);
  const auto secs = m7::parse_map(in, "test.map");
  ASSERT_EQ(secs.size(), 9u);  // vectors, open, fill, two strings, weights, .data.x, arena, stack fill
  EXPECT_EQ(secs[1].name, ".text._ZN4nnfc2nn5Model4openEPKvjPNS0_5ErrorE");
  EXPECT_EQ(secs[1].output, ".text");
  EXPECT_EQ(secs[1].address, 0x08000040u);
  EXPECT_EQ(secs[1].size, 0x100u);
  EXPECT_EQ(secs[1].file, "lib/libnnfc_nn_m7.a(model.cpp.obj)");
  EXPECT_EQ(secs[5].name, ".rodata.w");
  EXPECT_EQ(secs[5].size, 0x1cu);
}

TEST(MapSizes, AttributesFlashAndRamPerPart) {
  std::istringstream in(kMap);
  const auto parts = m7::sizes_by_part(m7::parse_map(in, "test.map"), classify);
  // engine: open 0x100 + its fill 4 + strings 0x10 (the overlapping 8 bytes of names.cpp not again)
  EXPECT_EQ(parts.at("engine").flash, 0x100u + 4 + 0x10);
  EXPECT_EQ(parts.at("engine").ram, 0u);
  EXPECT_EQ(parts.at("weights").flash, 0x1cu);
  EXPECT_EQ(parts.at("other").flash, 0x40u + 8);  // vectors + .data's load image
  EXPECT_EQ(parts.at("other").ram, 8u);           // .data
  EXPECT_EQ(parts.at("arena").ram, 0x180u);
  EXPECT_EQ(parts.at("arena").flash, 0u);
  EXPECT_EQ(parts.at("stack").ram, 0x400u);
}

TEST(MapSizes, RejectsAFileThatIsNotAMap) {
  std::istringstream in("hello\nworld\n");
  EXPECT_THROW(m7::parse_map(in, "notes.txt"), std::runtime_error);
  EXPECT_THROW(m7::parse_map_file("/nonexistent/x.map"), std::runtime_error);
}
