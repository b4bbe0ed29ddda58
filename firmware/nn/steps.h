// The step functions a plan points at (Step::run, Step::init); steps.cpp. Named here so that a plan
// prepared at build time (nn/prepare/) can refer to exactly the ones it uses.
#pragma once
#include "nn/model.h"

namespace nnfc::nn::detail {

void run_fc_f32(const ModelBase& m, const Step& s, uint8_t* arena);
// kFcF32 in the portable sum order on every target (kernels::fully_connected_f32_reference): the plan's
// float FULLY_CONNECTED steps before a QUANTIZE step use it (model_steps.cpp).
void run_fc_f32_reference(const ModelBase& m, const Step& s, uint8_t* arena);
void run_fc_i8(const ModelBase& m, const Step& s, uint8_t* arena);
void init_fc_i8(const ModelBase& m, const Step& s, uint8_t* arena);
void run_binary_f32(const ModelBase& m, const Step& s, uint8_t* arena);
void run_binary_broadcast_f32(const ModelBase& m, const Step& s, uint8_t* arena);
void run_clamp_f32(const ModelBase& m, const Step& s, uint8_t* arena);
void run_tanh_f32(const ModelBase& m, const Step& s, uint8_t* arena);
void run_logistic_f32(const ModelBase& m, const Step& s, uint8_t* arena);
void run_copy(const ModelBase& m, const Step& s, uint8_t* arena);
void run_quantize(const ModelBase& m, const Step& s, uint8_t* arena);
void run_dequantize(const ModelBase& m, const Step& s, uint8_t* arena);
void run_lut_i8(const ModelBase& m, const Step& s, uint8_t* arena);
void init_lut_i8(const ModelBase& m, const Step& s, uint8_t* arena);
void run_binary_i8(const ModelBase& m, const Step& s, uint8_t* arena);
void init_binary_i8(const ModelBase& m, const Step& s, uint8_t* arena);

}  // namespace nnfc::nn::detail
