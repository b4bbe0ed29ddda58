// Exact guest instruction counts of a Cortex-M7 image on QEMU's mps2-an500 board (host side, used by
// `nnfc bench m7`). QEMU runs the image one instruction per translation block (-singlestep) with block
// chaining off and its execution log on (-d exec,nochain): every executed instruction is then one
// "Trace" line with its address, streamed through a pipe and counted here, never stored. A "Stopped
// execution of TB chain" line means the block before it was entered but not run (an interrupt or exit
// request came first), a "cpu_io_recompile: rewound" line (-icount only) that it was cut short at an I/O
// access and is run again: that line's instruction is not counted. Regions: each pass from the first
// instruction of the function BEGIN (counted) to the first instruction of END (not counted), as the
// firmware's bench_begin()/bench_end() markers (firmware/boards/cortex_m7/bench.h) mark them.
// Needs Debian's qemu-system-arm and binutils-arm-none-eabi (nm).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace nnfc::bench::m7 {

// Counts a QEMU execution log fed in arbitrary chunks (lines may be split between chunks).
class ExecLogCounter {
 public:
  // `begin`/`end`: addresses of the marker functions' first instructions (Thumb bit ignored); 0 = none.
  ExecLogCounter(uint32_t begin, uint32_t end);
  void feed(std::string_view chunk);
  void finish();  // after the last chunk: counts a last line that had no newline
  uint64_t total() const { return total_; }
  const std::vector<uint64_t>& regions() const { return regions_; }
  uint64_t lines_not_run() const { return not_run_; }  // "Stopped execution" lines seen

 private:
  void line(std::string_view l);
  void commit();  // counts the pending instruction
  uint32_t begin_, end_;
  std::string partial_;
  bool pending_ = false;
  uint32_t pending_pc_ = 0;
  uint64_t total_ = 0, not_run_ = 0;
  bool in_region_ = false;
  uint64_t region_start_ = 0;
  std::vector<uint64_t> regions_;
};

// The program counter of one "Trace" line of QEMU's -d exec log ("Trace 0: 0x7f.. [00000000/000012a4/
// 00000000/ff200000] name"), or false if the line is not one.
bool parse_trace_line(std::string_view line, uint32_t* pc);

// A function's address in an ELF (arm-none-eabi-nm), Thumb bit cleared; 0 if the ELF has no such symbol.
uint32_t symbol_address(const std::string& nm, const std::string& elf, const std::string& name);

struct CountOptions {
  std::string qemu = "qemu-system-arm";
  std::string nm = "arm-none-eabi-nm";
  std::string begin = "bench_begin", end = "bench_end";
  std::string extra_args;  // more QEMU arguments, already shell-quoted (e.g. "-append 'file'")
  int timeout_s = 300;
};

struct CountResult {
  uint64_t total = 0;
  std::vector<uint64_t> regions;
  int exit_status = -1;  // the firmware's (semihosting exit); 124 if QEMU was stopped by the timeout
  std::string console;   // what the firmware wrote (semihosting, QEMU's stderr)
};

// Runs `elf` under QEMU and counts; throws std::runtime_error if QEMU cannot be run.
CountResult count_instructions(const std::string& elf, const CountOptions& options = {});

// Runs `elf` under QEMU without counting (fast): exit status and console.
CountResult run_image(const std::string& elf, const CountOptions& options = {});

}  // namespace nnfc::bench::m7
