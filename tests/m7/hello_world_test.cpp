// TFLM's hello_world sine model (../shared/testdata/tflite, embedded at build time) on the emulated
// Cortex-M7: the int8 model gives TFLite's exact outputs 89, 125, 93, 4 for inputs -96, -63, -34, 0
// (PROVENANCE.md), and the float model TFLM's f(0)=0.0264, f(1)=0.8630, f(3)=0.1276, f(5)=-0.9565
// within 1e-4. The int8 path (requantization in 64-bit integer arithmetic) must be bit exact on the
// 32-bit target too. Exits 0 when all agree, 1 otherwise.
#include <stdint.h>

#include "console.h"
#include "nn/nn.h"

extern "C" {
extern const unsigned char hello_int8_tflite[];
extern const unsigned int hello_int8_tflite_len;
extern const unsigned char hello_float_tflite[];
extern const unsigned int hello_float_tflite_len;
}

namespace con = nnfc::m7::console;

namespace {
alignas(16) uint8_t g_arena[2048];
nnfc::nn::Model g_model;
nnfc::nn::Interpreter g_interp;

bool open(const unsigned char* data, unsigned int size) {
  nnfc::nn::Error err;
  if (g_model.open(data, size, &err) != nnfc::nn::Status::kOk ||
      g_interp.init(g_model, g_arena, sizeof g_arena, &err) != nnfc::nn::Status::kOk) {
    con::write("  FAIL: ");
    con::write(err.message);
    con::write("\n");
    return false;
  }
  return true;
}
}  // namespace

int main() {
  int failures = 0;
  con::write("hello_world_int8\n");
  if (!open(hello_int8_tflite, hello_int8_tflite_len) || !g_interp.input_i8(0) || !g_interp.output_i8(0)) {
    ++failures;
  } else {
    const int8_t in[4] = {-96, -63, -34, 0}, want[4] = {89, 125, 93, 4};
    for (int c = 0; c < 4; ++c) {
      g_interp.input_i8(0)[0] = in[c];
      g_interp.invoke();
      const int8_t got = g_interp.output_i8(0)[0];
      con::write(got == want[c] ? "  ok   " : "  FAIL ");
      con::write_int(in[c]);
      con::write(" -> ");
      con::write_int(got);
      con::write("\n");
      failures += got != want[c];
    }
  }
  con::write("hello_world_float\n");
  if (!open(hello_float_tflite, hello_float_tflite_len) || !g_interp.input_f32(0)) {
    ++failures;
  } else {
    const float in[4] = {0, 1, 3, 5}, want[4] = {0.0264f, 0.8630f, 0.1276f, -0.9565f};
    for (int c = 0; c < 4; ++c) {
      g_interp.input_f32(0)[0] = in[c];
      g_interp.invoke();
      const float got = g_interp.output_f32(0)[0];
      float d = got - want[c];
      d = d < 0 ? -d : d;
      const bool ok = d <= 1e-4f;
      con::write(ok ? "  ok   " : "  FAIL ");
      con::write_float(in[c], 2);
      con::write(" -> ");
      con::write_float(got, 6);
      con::write("\n");
      failures += ok ? 0 : 1;
    }
  }
  con::write(failures ? "m7_hello_world_test: FAILED\n" : "m7_hello_world_test: passed\n");
  return failures ? 1 : 0;
}
