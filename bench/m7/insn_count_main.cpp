// m7_insn_count ELF [BEGIN [END]] [-- QEMU ARGS...]: runs a Cortex-M7 image on QEMU mps2-an500 and
// prints "insncount: total=N region0=N ..." (bench/m7/insn_count.h); exits with the firmware's status.
#include <cstdio>
#include <exception>
#include <string>

#include "insn_count.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FIRMWARE.elf [BEGIN [END]] [-- qemu args]\n", argv[0]);
    return 2;
  }
  nnfc::bench::m7::CountOptions o;
  int i = 2;
  if (i < argc && std::string(argv[i]) != "--") o.begin = argv[i++];
  if (i < argc && std::string(argv[i]) != "--") o.end = argv[i++];
  if (i < argc && std::string(argv[i]) == "--") ++i;
  for (; i < argc; ++i) {
    std::string q = "'";
    for (const char* c = argv[i]; *c; ++c) q += *c == '\'' ? std::string("'\\''") : std::string(1, *c);
    o.extra_args += (o.extra_args.empty() ? "" : " ") + q + "'";
  }
  try {
    const auto r = nnfc::bench::m7::count_instructions(argv[1], o);
    std::fputs(r.console.c_str(), stderr);
    std::printf("insncount: total=%llu", static_cast<unsigned long long>(r.total));
    for (size_t k = 0; k < r.regions.size(); ++k)
      std::printf(" region%zu=%llu", k, static_cast<unsigned long long>(r.regions[k]));
    std::printf("\n");
    return r.exit_status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "m7_insn_count: %s\n", e.what());
    return 2;
  }
}
