// Real models written by other tools: the PX4 policies (golden outputs from Arm NN) and TFLM's
// hello_world sine model, float and int8 (expected values from TFLM's own test / real TFLite).
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "test_util.h"

namespace nnfc::nn::test {
namespace {

class NnPolicyGolden : public ::testing::TestWithParam<const char*> {};

TEST_P(NnPolicyGolden, MatchesArmNnWithin1e5) {
  const std::string name = GetParam();
  YAML::Node golden = YAML::LoadFile(testdata("tflite/policy_golden.json"));
  Bytes bytes = read_file(testdata("tflite/" + name));
  Runner r;
  ASSERT_EQ(r.open(bytes.data(), bytes.size()), Status::kOk) << r.error.message;
  int cases = 0;
  for (const auto& kv : golden["inputs"]) {
    const std::string input_name = kv.first.as<std::string>();
    std::vector<float> x;
    for (const auto& v : kv.second) x.push_back(v.as<float>());
    std::vector<float> y = r.run_f32(x);
    YAML::Node want = golden["models"][name][input_name];
    ASSERT_EQ(y.size(), want.size());
    for (size_t i = 0; i < y.size(); ++i)
      EXPECT_NEAR(y[i], want[i].as<double>(), 1e-5) << name << " input " << input_name << " output " << i;
    ++cases;
  }
  EXPECT_EQ(cases, 3);
}

INSTANTIATE_TEST_SUITE_P(Px4, NnPolicyGolden,
                         ::testing::Values("px4_x500_e2e_15088.tflite", "px4_fork_e2e_tanh_15248.tflite"));

TEST(NnPx4Policy, ShapesPlanAndFusion) {
  Bytes bytes = read_file(testdata("tflite/px4_x500_e2e_15088.tflite"));
  Model m;
  Error e;
  ASSERT_EQ(m.open(bytes.data(), bytes.size(), &e), Status::kOk) << e.message;
  ASSERT_EQ(m.num_inputs(), 1u);
  ASSERT_EQ(m.num_outputs(), 1u);
  EXPECT_EQ(m.input(0).type, TensorType::kFloat32);
  EXPECT_EQ(m.input(0).num_elements, 15u);
  EXPECT_EQ(m.output(0).num_elements, 4u);
  EXPECT_EQ(m.num_operators(), 5u);  // FC, ADD, FC, ADD, FC
  EXPECT_EQ(m.num_steps(), 3u);      // both FC+ADD pairs fused
  EXPECT_EQ(m.op(0).op, BuiltinOp::kFullyConnected);
  EXPECT_TRUE(m.op(0).keep_num_dims);
  EXPECT_EQ(m.op(0).inputs[2], -1);  // no bias: absent optional input
  EXPECT_EQ(m.op(1).activation, Activation::kRelu);
  // 15 -> 64 -> 32 -> 4 MLP
  EXPECT_EQ(m.macs(), 15u * 64 + 64 * 32 + 32 * 4);
  EXPECT_EQ(m.parameter_count(), 15u * 64 + 64 + 64 * 32 + 32 + 32 * 4 + 4);
  // Reuse: the input (15 floats) and the hidden layers never need all their buffers at once.
  EXPECT_LT(m.activation_bytes(), m.activation_bytes_without_reuse());
  EXPECT_LE(m.arena_bytes(), 1024u);
  // Zero-copy: weights point into the file bytes.
  const TensorInfo& w = m.tensor(size_t(m.op(0).inputs[1]));
  ASSERT_TRUE(w.is_constant());
  EXPECT_GE(w.data, bytes.data());
  EXPECT_LE(w.data + w.bytes, bytes.data() + bytes.size());
}

TEST(NnPx4Policy, ArenaChecks) {
  Bytes bytes = read_file(testdata("tflite/px4_x500_e2e_15088.tflite"));
  Model m;
  ASSERT_EQ(m.open(bytes.data(), bytes.size()), Status::kOk);
  alignas(16) static uint8_t arena[4096];
  Interpreter it;
  Error e;
  EXPECT_EQ(it.init(m, arena, m.arena_bytes() - 1, &e), Status::kArenaTooSmall);
  EXPECT_NE(std::string(e.message).find("arena"), std::string::npos);
  EXPECT_EQ(it.invoke(), Status::kBadArgument);
  EXPECT_EQ(it.init(m, arena + 4, sizeof(arena) - 4, &e), Status::kBadArgument);
  EXPECT_EQ(it.init(m, arena, m.arena_bytes(), &e), Status::kOk);
  Model unopened;
  EXPECT_EQ(it.init(unopened, arena, sizeof arena, &e), Status::kBadArgument);
}

TEST(NnPx4Policy, TanhVariantHasTanhStep) {
  Bytes bytes = read_file(testdata("tflite/px4_fork_e2e_tanh_15248.tflite"));
  Runner r;
  ASSERT_EQ(r.open(bytes.data(), bytes.size()), Status::kOk) << r.error.message;
  EXPECT_EQ(r.model.num_steps(), 4u);
  // A large input saturates tanh: every output within [-1, 1].
  std::vector<float> x(15, 50.0f);
  for (float y : r.run_f32(x)) {
    EXPECT_LE(y, 1.0f);
    EXPECT_GE(y, -1.0f);
  }
}

TEST(NnHelloWorld, FloatMatchesTflmValues) {
  Bytes bytes = read_file(testdata("tflite/hello_world_float.tflite"));
  Runner r;
  ASSERT_EQ(r.open(bytes.data(), bytes.size()), Status::kOk) << r.error.message;
  const float xs[] = {0.0f, 1.0f, 3.0f, 5.0f};
  const float want[] = {0.0264f, 0.8630f, 0.1276f, -0.9565f};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.run_f32({xs[i]})[0], want[i], 1e-4) << "x=" << xs[i];
}

TEST(NnHelloWorld, Int8MatchesTfliteExactly) {
  Bytes bytes = read_file(testdata("tflite/hello_world_int8.tflite"));
  Runner r;
  ASSERT_EQ(r.open(bytes.data(), bytes.size()), Status::kOk) << r.error.message;
  EXPECT_EQ(r.model.input(0).type, TensorType::kInt8);
  EXPECT_NEAR(r.model.input(0).scale, 0.024480f, 1e-6);
  EXPECT_EQ(r.model.input(0).zero_point, -128);
  EXPECT_EQ(r.model.output(0).zero_point, 5);
  const int8_t xs[] = {-96, -63, -34, 0};
  const int want[] = {89, 125, 93, 4};
  for (int i = 0; i < 4; ++i) {
    r.interp.input_i8(0)[0] = xs[i];
    ASSERT_EQ(r.interp.invoke(), Status::kOk);
    EXPECT_EQ(int(r.interp.output_i8(0)[0]), want[i]) << "input " << int(xs[i]);
  }
  EXPECT_EQ(r.interp.input_f32(0), nullptr);  // typed accessors refuse the wrong type
}

TEST(NnHelloWorld, MetadataIsReadable) {
  Bytes bytes = read_file(testdata("tflite/hello_world_float.tflite"));
  Model m;
  ASSERT_EQ(m.open(bytes.data(), bytes.size()), Status::kOk);
  bool found = false;
  for (size_t i = 0; i < m.num_metadata(); ++i) {
    MetadataInfo md = m.metadata(i);
    if (std::string(md.name) == "min_runtime_version") {
      found = true;
      ASSERT_GT(md.size, 0u);
      EXPECT_EQ(md.data[0], '1');  // a version string such as "1.x.y"
    }
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace nnfc::nn::test
