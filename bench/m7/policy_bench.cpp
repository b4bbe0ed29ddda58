// Instruction counts of one X500 policy inference (nn::Interpreter::invoke; nnfc's policy,
// models/x500_ppo.tflite) on the emulated M7, for bench/m7/insn_count.h. Regions: 0 = empty begin/end pair (subtract
// it), 1..3 = invoke() on the policy_golden.json inputs zeros, all 0.1, ramp. Also prints, as "bench: key=value" lines,
// the arena size, the engine objects' sizes and the stack depth of invoke() (painted stack). The same source built for
// the STM32H743 memory map gives the size figures (map file).
#include <stdint.h>

#include "bench.h"
#include "console.h"
#include "nn/nn.h"

extern "C" {
extern const unsigned char x500_tflite[];
extern const unsigned int x500_tflite_len;
extern uint32_t _sstack[];
// Named C symbols so that the size report finds them in the map file.
alignas(16) uint8_t nnfc_policy_arena[384];  // Model::arena_bytes() of the X500 policy; init() checks
// Capacity for either X500 policy: PX4's (12 tensors, 5 operators) and nnfc's (10 tensors, 3 operators).
nnfc::nn::SizedModel<12, 5> nnfc_policy_model;
nnfc::nn::Interpreter nnfc_policy_interpreter;
}

namespace con = nnfc::m7::console;

namespace {
void report(const char* key, uint64_t value) {
  con::write("bench: ");
  con::write(key);
  con::write("=");
  con::write_uint(value);
  con::write("\n");
}

const float kInputs[3][15] = {
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f},
    {0.0f, 0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f, 1.0f, 1.1f, 1.2f, 1.3f, 1.4f},
};
constexpr uint32_t kPaint = 0xA5A5A5A5u;

__attribute__((noinline)) uint32_t* stack_pointer() {
  uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}
}  // namespace

int main() {
  nnfc::nn::Error err;
  if (nnfc_policy_model.open(x500_tflite, x500_tflite_len, &err) != nnfc::nn::Status::kOk ||
      nnfc_policy_interpreter.init(nnfc_policy_model, nnfc_policy_arena, sizeof nnfc_policy_arena, &err) !=
          nnfc::nn::Status::kOk) {
    con::write("policy_bench: ");
    con::write(err.message);
    con::write("\n");
    return 1;
  }
  bench_begin();
  bench_end();
  for (const auto& in : kInputs) {
    float* x = nnfc_policy_interpreter.input_f32(0);
    for (int i = 0; i < 15; ++i) x[i] = in[i];
    bench_begin();
    nnfc_policy_interpreter.invoke();
    bench_end();
  }
  // Stack depth of invoke(): paint below the current frame, run once more, find the deepest change.
  uint32_t* sp = stack_pointer() - 16;
  for (uint32_t* p = _sstack; p < sp; ++p) *p = kPaint;
  nnfc_policy_interpreter.invoke();
  uint32_t* low = _sstack;
  while (low < sp && *low == kPaint) ++low;
  report("stack_bytes_invoke",
         static_cast<uint64_t>(reinterpret_cast<uintptr_t>(sp) - reinterpret_cast<uintptr_t>(low)));
  report("arena_bytes", nnfc_policy_model.arena_bytes());
  report("model_object_bytes", sizeof(nnfc_policy_model));
  report("interpreter_object_bytes", sizeof(nnfc::nn::Interpreter));
  report("model_file_bytes", x500_tflite_len);
  const float* y = nnfc_policy_interpreter.output_f32(0);
  con::write("bench: last_output=");
  for (int k = 0; k < 4; ++k) {
    con::write(k ? "," : "");
    con::write_float(y[k]);
  }
  con::write("\n");
  return 0;
}
