// Instruction counts of any .tflite on the emulated M7: the model is read at run time from the host
// file named on the command line (QEMU -append PATH, through semihosting), so `nnfc bench m7` can
// measure models it makes itself (the int8 X500 policy). Input: zeros (float) or the zero point (int8).
// Regions: 0 = empty pair, 1..3 = invoke(). Prints "bench: key=value" lines.
#include <stdint.h>

#include "bench.h"
#include "console.h"
#include "nn/nn.h"
#include "semihosting.h"

namespace con = nnfc::m7::console;

namespace {
alignas(16) uint8_t g_model_bytes[256 * 1024];
alignas(16) uint8_t g_arena[32 * 1024];
nnfc::nn::Model g_model;
nnfc::nn::Interpreter g_interp;
char g_cmdline[512];

void report(const char* key, uint64_t value) {
  con::write("bench: ");
  con::write(key);
  con::write("=");
  con::write_uint(value);
  con::write("\n");
}
}  // namespace

int main() {
  if (!nnfc::m7::semihost_cmdline(g_cmdline, sizeof g_cmdline)) {
    con::write("model_file_bench: no command line\n");
    return 2;
  }
  // The last word is the model path (QEMU puts the kernel's path first).
  const char* path = g_cmdline;
  for (const char* p = g_cmdline; *p; ++p)
    if (*p == ' ' && p[1] && p[1] != ' ') path = p + 1;
  const int32_t size = nnfc::m7::semihost_read_file(path, g_model_bytes, sizeof g_model_bytes);
  if (size < 0) {
    con::write("model_file_bench: cannot read ");
    con::write(path);
    con::write("\n");
    return 2;
  }
  nnfc::nn::Error err;
  if (g_model.open(g_model_bytes, static_cast<size_t>(size), &err) != nnfc::nn::Status::kOk ||
      g_interp.init(g_model, g_arena, sizeof g_arena, &err) != nnfc::nn::Status::kOk) {
    con::write("model_file_bench: ");
    con::write(path);
    con::write(": ");
    con::write(err.message);
    con::write("\n");
    return 1;
  }
  const auto& in = g_model.input(0);
  bench_begin();
  bench_end();
  for (int pass = 0; pass < 3; ++pass) {
    if (float* x = g_interp.input_f32(0)) {
      for (uint32_t i = 0; i < in.num_elements; ++i) x[i] = 0.1f * pass;
    } else if (int8_t* q = g_interp.input_i8(0)) {
      for (uint32_t i = 0; i < in.num_elements; ++i) q[i] = static_cast<int8_t>(in.zero_point + pass);
    }
    bench_begin();
    g_interp.invoke();
    bench_end();
  }
  report("file_model_bytes", static_cast<uint64_t>(size));
  report("file_model_arena_bytes", g_model.arena_bytes());
  return 0;
}
