// Each supported op in a small model written with the test builder, values worked out by hand.
#include <cmath>
#include <fstream>
#include <iterator>

#include "nn/steps.h"
#include "test_util.h"
#include "tflite_builder.h"

namespace nnfc::nn::test {
namespace {

constexpr int32_t kAdd = 0, kDequantize = 6, kFc = 9, kLogistic = 14, kMul = 18, kRelu = 19, kRelu6 = 21, kReshape = 22,
                  kTanh = 28, kSub = 41, kQuantize = 114;
constexpr uint8_t kFcOpts = 8, kAddOpts = 11, kMulOpts = 21, kSubOpts = 28;

TTensor f32(std::vector<int32_t> shape, uint32_t buffer = 0) { return TTensor{shape, 0, buffer, "f", {}, {}, 0}; }

struct Built {
  std::vector<uint8_t> bytes;
  Runner r;
  Status open(const TModel& m) {
    bytes = build(m);
    return r.open(bytes.data(), bytes.size());
  }
};

// y = x W^T + b on [batch..., 3] -> [batch..., 2]
TModel fc_model(bool bias, bool keep, std::vector<int32_t> in_shape, std::vector<int32_t> out_shape, int8_t act) {
  TModel m;
  int x = m.add_tensor(f32(in_shape));
  int w = m.add_tensor(f32({2, 3}, m.add_buffer(std::vector<float>{1, 0, -1, 0.5f, 0.5f, 0.5f})));
  int b = bias ? m.add_tensor(f32({2}, m.add_buffer(std::vector<float>{10, -1}))) : -1;
  int y = m.add_tensor(f32(out_shape));
  TOp op{kFc, {x, w, b}, {y}};
  op.options_type = kFcOpts;
  op.activation = act;
  op.keep_num_dims = keep;
  m.ops.push_back(op);
  m.inputs = {x};
  m.outputs = {y};
  return m;
}

TEST(NnOps, FullyConnectedKeepNumDims) {
  Built b;
  ASSERT_EQ(b.open(fc_model(true, true, {2, 1, 3}, {2, 1, 2}, 0)), Status::kOk) << b.r.error.message;
  auto y = b.r.run_f32({1, 2, 3, -1, 0, 1});
  ASSERT_EQ(y.size(), 4u);
  EXPECT_FLOAT_EQ(y[0], 8.0f);  // 1 - 3 + 10
  EXPECT_FLOAT_EQ(y[1], 2.0f);  // 3 - 1
  EXPECT_FLOAT_EQ(y[2], 8.0f);  // -1 - 1 + 10
  EXPECT_FLOAT_EQ(y[3], -1.0f);
  // keep_num_dims with a flattened output shape is inconsistent.
  EXPECT_EQ(b.open(fc_model(true, true, {2, 1, 3}, {2, 2}, 0)), Status::kBadTensor);
}

TEST(NnOps, FullyConnectedFlattensWithoutKeepNumDims) {
  Built b;
  ASSERT_EQ(b.open(fc_model(false, false, {2, 1, 3}, {2, 2}, 3)), Status::kOk) << b.r.error.message;  // RELU6
  auto y = b.r.run_f32({1, 2, 3, 7, 7, 7});
  EXPECT_FLOAT_EQ(y[0], 0.0f);  // -2 -> 0
  EXPECT_FLOAT_EQ(y[1], 3.0f);
  EXPECT_FLOAT_EQ(y[2], 0.0f);
  EXPECT_FLOAT_EQ(y[3], 6.0f);  // 10.5 -> 6
}

TEST(NnOps, FusedBiasAddGivesSameAsSeparateOps) {
  // FC (no bias) -> ADD(const [2], RELU): fused into one step, same values as the two ops by hand.
  TModel m = fc_model(false, true, {1, 3}, {1, 2}, 0);
  int y1 = m.add_tensor(f32({1, 2}));
  int bias = m.add_tensor(f32({2}, m.add_buffer(std::vector<float>{10, -5})));
  TOp add{kAdd, {m.outputs[0], bias}, {y1}};
  add.options_type = kAddOpts;
  add.activation = 1;
  m.ops.push_back(add);
  m.outputs = {y1};
  Built b;
  ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
  EXPECT_EQ(b.r.model.num_operators(), 2u);
  EXPECT_EQ(b.r.model.num_steps(), 1u);
  auto y = b.r.run_f32({1, 2, 3});
  EXPECT_FLOAT_EQ(y[0], 8.0f);  // -2 + 10
  EXPECT_FLOAT_EQ(y[1], 0.0f);  // 3 - 5 -> RELU
}

TEST(NnOps, AddSubMulWithBroadcasting) {
  const std::pair<int32_t, uint8_t> ops[] = {{kAdd, kAddOpts}, {kSub, kSubOpts}, {kMul, kMulOpts}};
  const float want[3][6] = {{11, 21, 31, 12, 22, 32}, {-9, -19, -29, -8, -18, -28}, {10, 20, 30, 20, 40, 60}};
  for (int k = 0; k < 3; ++k) {
    TModel m;
    int a = m.add_tensor(f32({2, 1}));
    int c = m.add_tensor(f32({3}, m.add_buffer(std::vector<float>{10, 20, 30})));  // rank 2 vs rank 1
    int y = m.add_tensor(f32({2, 3}));
    TOp op{ops[k].first, {a, c}, {y}};
    op.options_type = ops[k].second;
    m.ops.push_back(op);
    m.inputs = {a};
    m.outputs = {y};
    Built b;
    ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
    auto out = b.r.run_f32({1, 2});
    for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(out[i], want[k][i]) << "op " << k << " element " << i;
  }
}

TEST(NnOps, Int8AddSubMulWithBroadcasting) {
  // a [2,1] scale 0.5 zp -1: q {9, 1} = {5, 1}; b [3] scale 0.25 zp 2: q {10, 6, -2} = {2, 1, -1};
  // output scale 1 zp 3. Real results are integers, so any correct requantization gives them exactly.
  const std::pair<int32_t, uint8_t> ops[] = {{kAdd, kAddOpts}, {kSub, kSubOpts}, {kMul, kMulOpts}};
  const int want[3][6] = {{10, 9, 7, 6, 5, 3},    // a + b: 7 6 4 / 3 2 0
                          {6, 7, 9, 3, 3, 5},     // a - b: 3 4 6 / -1 0 2, fused RELU clamps -1 to 0 (q 3)
                          {13, 8, -2, 5, 4, 2}};  // a * b: 10 5 -5 / 2 1 -1
  for (int k = 0; k < 3; ++k) {
    TModel m;
    int a = m.add_tensor(TTensor{{2, 1}, 9, 0, "a", {0.5f}, {-1}, 0});
    int c = m.add_tensor(TTensor{{3}, 9, m.add_buffer(std::vector<int8_t>{10, 6, -2}), "b", {0.25f}, {2}, 0});
    int y = m.add_tensor(TTensor{{2, 3}, 9, 0, "y", {1.0f}, {3}, 0});
    TOp op{ops[k].first, {a, c}, {y}};
    op.options_type = ops[k].second;
    op.activation = k == 1 ? 1 : 0;
    op.version = 2;
    m.ops.push_back(op);
    m.inputs = {a};
    m.outputs = {y};
    Built b;
    ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
    b.r.interp.input_i8(0)[0] = 9;
    b.r.interp.input_i8(0)[1] = 1;
    ASSERT_EQ(b.r.interp.invoke(), Status::kOk);
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(int(b.r.interp.output_i8(0)[i]), want[k][i]) << "op " << k << " element " << i;
  }
}

TEST(NnOps, BroadcastOutputShapeChecked) {
  TModel m;
  int a = m.add_tensor(f32({2, 1}));
  int c = m.add_tensor(f32({3}, m.add_buffer(std::vector<float>{1, 2, 3})));
  int y = m.add_tensor(f32({2, 2}));  // should be [2, 3]
  m.ops.push_back(TOp{kAdd, {a, c}, {y}});
  m.inputs = {a};
  m.outputs = {y};
  Built b;
  EXPECT_EQ(b.open(m), Status::kBadTensor);
  EXPECT_NE(std::string(b.r.error.message).find("broadcast"), std::string::npos) << b.r.error.message;
}

TEST(NnOps, UnaryActivationsAndReshape) {
  // x[2,3] -> RELU -> RELU6 -> RESHAPE [3,2] -> TANH ; and LOGISTIC in a second model
  TModel m;
  int x = m.add_tensor(f32({2, 3}));
  int r1 = m.add_tensor(f32({2, 3}));
  int r2 = m.add_tensor(f32({2, 3}));
  int r3 = m.add_tensor(f32({3, 2}));
  int shape = m.add_tensor(TTensor{{2}, 2, m.add_buffer(std::vector<int32_t>{3, 2}), "shape", {}, {}, 0});
  int y = m.add_tensor(f32({3, 2}));
  m.ops.push_back(TOp{kRelu, {x}, {r1}});
  m.ops.push_back(TOp{kRelu6, {r1}, {r2}});
  m.ops.push_back(TOp{kReshape, {r2, shape}, {r3}});
  m.ops.push_back(TOp{kTanh, {r3}, {y}});
  m.inputs = {x};
  m.outputs = {y};
  Built b;
  ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
  auto out = b.r.run_f32({-1, 0.5f, 3, 7, 100, -0.0f});
  const float clamped[] = {0, 0.5f, 3, 6, 6, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(out[i], std::tanh(double(clamped[i])), 1e-6);

  m.ops[3].code = kLogistic;
  ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
  out = b.r.run_f32({-1, 0.5f, 3, 7, 100, -0.0f});
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(out[i], 1.0 / (1.0 + std::exp(-double(clamped[i]))), 1e-6);
}

TEST(NnOps, QuantizeDequantizeRoundTrip) {
  TModel m;
  int x = m.add_tensor(f32({4}));
  TTensor q{{4}, 9, 0, "q", {0.5f}, {1}, 0};
  int qi = m.add_tensor(q);
  int y = m.add_tensor(f32({4}));
  m.ops.push_back(TOp{kQuantize, {x}, {qi}});
  m.ops.push_back(TOp{kDequantize, {qi}, {y}});
  m.inputs = {x};
  m.outputs = {y};
  Built b;
  ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
  auto out = b.r.run_f32({1.26f, -0.25f, 1000.0f, 0.0f});
  // q = round(x / 0.5) + 1, clamped; back: 0.5 * (q - 1)
  EXPECT_FLOAT_EQ(out[0], 1.5f);
  EXPECT_FLOAT_EQ(out[1], -0.5f);
  EXPECT_FLOAT_EQ(out[2], 63.0f);
  EXPECT_FLOAT_EQ(out[3], 0.0f);
}

// float FC, QUANTIZE, DEQUANTIZE, float FC: the shape of nnfc export --int8's hybrid scheme.
TModel hybrid_model() {
  TModel m;
  int x = m.add_tensor(f32({1, 3}));
  int w0 = m.add_tensor(f32({2, 3}, m.add_buffer(std::vector<float>{1, 0, -1, 0.5f, 0.5f, 0.5f})));
  int b0 = m.add_tensor(f32({2}, m.add_buffer(std::vector<float>{10, -1})));
  int h = m.add_tensor(f32({1, 2}));
  int q = m.add_tensor(TTensor{{1, 2}, 9, 0, "q", {0.5f}, {1}, 0});
  int d = m.add_tensor(f32({1, 2}));
  int w1 = m.add_tensor(f32({2, 2}, m.add_buffer(std::vector<float>{1, 0, 0, -1})));
  int y = m.add_tensor(f32({1, 2}));
  TOp fc0{kFc, {x, w0, b0}, {h}};
  fc0.options_type = kFcOpts;
  m.ops.push_back(fc0);
  m.ops.push_back(TOp{kQuantize, {h}, {q}});
  m.ops.push_back(TOp{kDequantize, {q}, {d}});
  TOp fc1{kFc, {d, w1, -1}, {y}};
  fc1.options_type = kFcOpts;
  m.ops.push_back(fc1);
  m.inputs = {x};
  m.outputs = {y};
  return m;
}

// A float FULLY_CONNECTED whose result is quantized later (nnfc export --int8's float first layer) runs
// the portable sum order on every target, so that the M7 rounds it as its SITL twin does; one after the
// last QUANTIZE, and every layer of a float model, keeps the target's fast kernel (kernels_m7.cpp).
TEST(NnOps, FloatLayersBeforeAQuantizeRunInThePortableOrder) {
  TModel m = hybrid_model();
  Built b;
  ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
  ASSERT_EQ(b.r.model.num_steps(), 4u);
  EXPECT_EQ(b.r.model.step(0).run, detail::run_fc_f32_reference);
  EXPECT_EQ(b.r.model.step(3).run, detail::run_fc_f32);
  auto out = b.r.run_f32({1, 2, 3});
  EXPECT_FLOAT_EQ(out[0], 8.0f);   // 1 - 3 + 10, quantized exactly (q = 17)
  EXPECT_FLOAT_EQ(out[1], -2.0f);  // -(3 - 1)

  Built f;
  ASSERT_EQ(f.open(fc_model(true, false, {1, 3}, {1, 2}, 0)), Status::kOk) << f.r.error.message;
  EXPECT_EQ(f.r.model.step(0).run, detail::run_fc_f32);
}

// int8 FULLY_CONNECTED with per-channel weight scales (the values of Int8FullyConnectedPerChannel).
TModel int8_fc_model() {
  TModel m;
  int x = m.add_tensor(TTensor{{1, 2}, 9, 0, "x", {1.0f}, {-1}, 0});
  int w =
      m.add_tensor(TTensor{{2, 2}, 9, m.add_buffer(std::vector<int8_t>{1, 2, 3, -4}), "w", {1.0f, 0.5f}, {0, 0}, 0});
  int bias = m.add_tensor(TTensor{{2}, 2, m.add_buffer(std::vector<int32_t>{5, -6}), "b", {1.0f, 0.5f}, {0, 0}, 0});
  int y = m.add_tensor(TTensor{{1, 2}, 9, 0, "y", {2.0f}, {3}, 0});
  TOp op{kFc, {x, w, bias}, {y}};
  op.version = 4;
  m.ops.push_back(op);
  m.inputs = {x};
  m.outputs = {y};
  return m;
}

TEST(NnOps, Int8FullyConnectedPerChannel) {
  // input scale 1, zero point -1; weight scales {1, 0.5} on dim 0; output scale 2, zero point 3:
  // effective multipliers 0.5 and 0.25 (hand values as in the kernel test): outputs -8 and 29.
  TModel m = int8_fc_model();
  const size_t w = 1;  // the weights tensor
  Built b;
  ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
  b.r.interp.input_i8(0)[0] = 10;
  b.r.interp.input_i8(0)[1] = -20;
  ASSERT_EQ(b.r.interp.invoke(), Status::kOk);
  EXPECT_EQ(b.r.interp.output_i8(0)[0], -8);
  EXPECT_EQ(b.r.interp.output_i8(0)[1], 29);
  EXPECT_GT(b.r.model.arena_bytes(), b.r.model.activation_bytes());  // multipliers live in the arena

  // int8 weights with a non-zero zero point are refused.
  m.tensors[w].zero_point = {0, 1};
  EXPECT_EQ(b.open(m), Status::kBadTensor);
}

// One Model object opened again with another file (a policy upload, nnfc's tools) holds exactly what a
// fresh one holds: nothing of the first file's plan, kernels, arena or quantization is left behind
// (small models of each kind here, and the shipped policies).
TEST(NnOps, ReopeningWithAnotherModelMatchesAFreshOpen) {
  TModel lut;
  {
    int x = lut.add_tensor(TTensor{{5}, 9, 0, "x", {0.05f}, {3}, 0});
    int y = lut.add_tensor(TTensor{{5}, 9, 0, "y", {1.0f / 128}, {0}, 0});
    TOp op{kTanh, {x}, {y}};
    op.version = 2;
    lut.ops.push_back(op);
    lut.inputs = {x};
    lut.outputs = {y};
  }
  const std::vector<TModel> models = {hybrid_model(), fc_model(true, false, {1, 3}, {1, 2}, 0),
                                      fc_model(false, true, {2, 3}, {2, 2}, 3), int8_fc_model(), lut};
  std::vector<std::vector<uint8_t>> files;
  for (const TModel& m : models) files.push_back(build(m));
  for (const char* shipped : {"/models/x500_ppo.tflite", "/models/lmf_ppo.tflite"}) {
    std::ifstream f(std::string(NNFC_SOURCE_DIR) + shipped, std::ios::binary);
    files.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    ASSERT_GT(files.back().size(), 1000u) << shipped;
  }
  auto run = [](Runner& r) {
    uint8_t* in = static_cast<uint8_t*>(r.interp.input(0));
    const TensorInfo& ti = r.model.input(0);
    if (ti.type == TensorType::kFloat32)
      for (uint32_t i = 0; i < ti.num_elements; ++i) r.interp.input_f32(0)[i] = 0.75f * float(i) - 1.f;
    else
      for (uint32_t i = 0; i < ti.bytes; ++i) in[i] = uint8_t(37 * i + 11);
    EXPECT_EQ(r.interp.invoke(), Status::kOk);
    const uint8_t* out = static_cast<const uint8_t*>(r.interp.output(0));
    return std::vector<uint8_t>(out, out + r.model.output(0).bytes);
  };
  for (size_t a = 0; a < files.size(); ++a)
    for (size_t b = 0; b < files.size(); ++b) {
      SCOPED_TRACE("first " + std::to_string(a) + ", then " + std::to_string(b));
      Runner reused, fresh;
      ASSERT_EQ(reused.open(files[a].data(), files[a].size()), Status::kOk) << reused.error.message;
      run(reused);
      ASSERT_EQ(reused.open(files[b].data(), files[b].size()), Status::kOk) << reused.error.message;
      ASSERT_EQ(fresh.open(files[b].data(), files[b].size()), Status::kOk) << fresh.error.message;
      ASSERT_EQ(reused.model.num_steps(), fresh.model.num_steps());
      ASSERT_EQ(reused.model.num_tensors(), fresh.model.num_tensors());
      EXPECT_EQ(reused.model.arena_bytes(), fresh.model.arena_bytes());
      for (size_t k = 0; k < fresh.model.num_steps(); ++k) {
        const detail::Step &x = reused.model.step(k), &y = fresh.model.step(k);
        EXPECT_TRUE(x.run == y.run && x.init == y.init && x.kind == y.kind && x.per_channel == y.per_channel &&
                    x.a == y.a && x.b == y.b && x.c == y.c && x.out == y.out && x.n == y.n && x.lo == y.lo &&
                    x.hi == y.hi && x.qlo == y.qlo && x.qhi == y.qhi && x.scale == y.scale &&
                    x.zero_point == y.zero_point && x.persistent == y.persistent)
            << "step " << k;
      }
      for (size_t t = 0; t < fresh.model.num_tensors(); ++t) {
        const TensorInfo &x = reused.model.tensor(t), &y = fresh.model.tensor(t);
        EXPECT_TRUE(x.arena_offset == y.arena_offset && x.bytes == y.bytes && x.type == y.type &&
                    x.num_scales == y.num_scales && x.scale == y.scale && x.zero_point == y.zero_point &&
                    x.quantized_dimension == y.quantized_dimension)
            << "tensor " << t;
      }
      EXPECT_EQ(run(reused), run(fresh));
    }
}

TEST(NnOps, Int8TanhAndLogisticByTable) {
  // input scale 0.05, zero point 3 (q = 13 is 0.5); outputs as the export/ int8 models write them:
  // tanh scale 1/128 zp 0, logistic scale 1/256 zp -128. Values: round(f(x) * 128) or round(f(x) * 256) - 128.
  for (int32_t code : {kTanh, kLogistic}) {
    TModel m;
    int x = m.add_tensor(TTensor{{5}, 9, 0, "x", {0.05f}, {3}, 0});
    int y = code == kTanh ? m.add_tensor(TTensor{{5}, 9, 0, "y", {1.0f / 128}, {0}, 0})
                          : m.add_tensor(TTensor{{5}, 9, 0, "y", {1.0f / 256}, {-128}, 0});
    TOp op{code, {x}, {y}};
    op.version = 2;
    m.ops.push_back(op);
    m.inputs = {x};
    m.outputs = {y};
    Built b;
    ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
    const int8_t in[5] = {-128, 3, 13, -7, 23};
    for (int i = 0; i < 5; ++i) b.r.interp.input_i8(0)[i] = in[i];
    ASSERT_EQ(b.r.interp.invoke(), Status::kOk);
    // tanh: -6.55 -> -128 (saturated), 0 -> 0, 0.5 -> 59.15 -> 59, -0.5 -> -59, 1.0 -> 97.48 -> 97
    // logistic: -6.55 -> 0.37 -> -128, 0 -> 128 - 128 = 0, 0.5 -> 159.35 -> 31, -0.5 -> 96.65 -> -31, 1.0 -> 187.15 ->
    // 59
    const int want_tanh[5] = {-128, 0, 59, -59, 97}, want_logistic[5] = {-128, 0, 31, -31, 59};
    for (int i = 0; i < 5; ++i)
      EXPECT_EQ(int(b.r.interp.output_i8(0)[i]), code == kTanh ? want_tanh[i] : want_logistic[i]) << code << " " << i;
  }
}

TEST(NnOps, EffectiveOpCodeIsMaxOfBothFields) {
  TModel m = fc_model(true, false, {1, 3}, {1, 2}, 0);
  m.ops[0].code = 0;               // builtin_code says ADD ...
  m.ops[0].deprecated_code = kFc;  // ... deprecated_builtin_code says FULLY_CONNECTED: max wins
  Built b;
  ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
  EXPECT_EQ(b.r.model.op(0).op, BuiltinOp::kFullyConnected);
  m.ops[0].code = 150;  // GELU, written with the placeholder 127 in the old field
  m.ops[0].deprecated_code = 127;
  EXPECT_EQ(b.open(m), Status::kUnsupportedOp);
  EXPECT_NE(std::string(b.r.error.message).find("GELU"), std::string::npos) << b.r.error.message;
}

TEST(NnOps, UnsupportedOpsReportedByName) {
  TModel m = fc_model(true, false, {1, 3}, {1, 2}, 0);
  m.ops[0].code = 3;
  m.ops[0].options_type = 0;
  Built b;
  EXPECT_EQ(b.open(m), Status::kUnsupportedOp);
  EXPECT_NE(std::string(b.r.error.message).find("CONV_2D"), std::string::npos) << b.r.error.message;
  m.ops[0].code = 32;
  m.ops[0].custom = "MySecretOp";
  EXPECT_EQ(b.open(m), Status::kUnsupportedOp);
  EXPECT_NE(std::string(b.r.error.message).find("MySecretOp"), std::string::npos) << b.r.error.message;
  m.ops[0] = fc_model(true, false, {1, 3}, {1, 2}, 0).ops[0];
  m.ops[0].version = 99;
  EXPECT_EQ(b.open(m), Status::kUnsupportedOp);
  EXPECT_NE(std::string(b.r.error.message).find("version"), std::string::npos) << b.r.error.message;
  m.ops[0].version = 1;
  m.ops[0].activation = 4;  // fused TANH: not a FULLY_CONNECTED activation we run
  EXPECT_EQ(b.open(m), Status::kUnsupportedOp);
}

TEST(NnOps, MetadataNamesAndContents) {
  TModel m = fc_model(true, false, {1, 3}, {1, 2}, 0);
  std::string json = "{\"observation\": 15}";
  m.metadata.push_back({"nnfc_spec", m.add_buffer(std::vector<char>(json.begin(), json.end()))});
  Built b;
  ASSERT_EQ(b.open(m), Status::kOk) << b.r.error.message;
  ASSERT_EQ(b.r.model.num_metadata(), 1u);
  MetadataInfo md = b.r.model.metadata(0);
  EXPECT_STREQ(md.name, "nnfc_spec");
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(md.data), md.size), json);
}

}  // namespace
}  // namespace nnfc::nn::test
