// A deterministic model of one inference's time on the paper's target (STM32H743, Cortex-M7 at 460 MHz),
// for boards whose own clock says nothing about the target (SITL). NN_INF_BUDGET_US is judged on it in
// SITL, so a flight's outcome never depends on host timing noise (a wall-clock check fired in about 1 of
// 90 SITL flights); on the Cortex-M7 build the module measures the real time instead.
//
// Instructions from the Cortex-M7 instruction counter (`nnfc bench m7`, the FULLY_CONNECTED kernels of
// firmware/nn): per multiply-accumulate, per plan step (a layer: its loop set-up, bias, activation) and
// per invoke; then a cycles-per-instruction figure that covers flash wait states and FPU stalls with
// margin (the counter counts instructions, not cycles).
#pragma once
#include <stdint.h>

#include "nn/nn.h"

namespace nnfc::neural_control {

inline constexpr float kTargetCoreMhz = 460.f;       // STM32H743 as on the Pixracer Pro (CONVENTIONS.md)
inline constexpr float kInstructionsPerMac = 1.25f;  // measured: see README.md (inference cost model)
inline constexpr float kInstructionsPerStep = 150.f;
inline constexpr float kInstructionsPerInvoke = 300.f;
inline constexpr float kCyclesPerInstruction = 2.f;  // conservative; the M7 dual-issues at best 0.5

inline uint32_t modeled_inference_us(uint64_t macs, uint64_t steps) {
  const float instructions = kInstructionsPerMac * static_cast<float>(macs) +
                             kInstructionsPerStep * static_cast<float>(steps) + kInstructionsPerInvoke;
  const float us = instructions * kCyclesPerInstruction / kTargetCoreMhz;
  return static_cast<uint32_t>(us) + 1;  // rounded up, never 0 (0 means "measure")
}

inline uint32_t modeled_inference_us(const nn::ModelBase& model) {
  return modeled_inference_us(model.macs(), model.num_steps());
}

}  // namespace nnfc::neural_control
