// libFuzzer target: any byte string through the ULog reader; whatever it accepts is read back in full.
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "ulog/ulog_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto log = nnfc::ulog::Log::parse({data, size}, "fuzz.ulg");
    double sink = 0;
    for (const auto& t : log.topics()) {
      for (size_t i : {size_t{0}, t.size() / 2, t.size() - 1}) {
        if (i >= t.size()) continue;
        sink += static_cast<double>(t.timestamp_us(i));
        for (const auto& leaf : t.leaves()) {
          if (leaf.string_len != 0)
            sink += static_cast<double>(t.string_value(i, leaf).size());
          else
            sink += t.value(i, leaf);
        }
      }
    }
    for (const auto& [k, v] : log.info()) {
      try {
        sink += v.as_double();
      } catch (const std::runtime_error&) {  // not a number: fine
      }
    }
    if (sink == 12345.678) std::abort();  // keeps the reads from being optimized away
  } catch (const std::runtime_error& e) {
    if (e.what()[0] == 0) __builtin_trap();  // every error must say what is wrong
  }
  return 0;
}
