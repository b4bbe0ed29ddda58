// Per-object capacities (SizedModel<T, O>) and plans prepared at build time (nn_prepare): a model above
// the capacity is rejected naming the limit; a prepared plan is the one Model::open makes of the same
// file and computes the same outputs, bit for bit.
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <type_traits>

#include "test_util.h"

extern const nnfc::nn::ModelBase prepared_px4_x500;
extern const nnfc::nn::ModelBase prepared_px4_fork_tanh;
extern const nnfc::nn::ModelBase prepared_hello_int8;
extern const nnfc::nn::ModelBase prepared_hello_float;

namespace nnfc::nn::test {
namespace {

TEST(NnCapacity, ModelSizedForThePolicyOpensIt) {
  const Bytes b = read_file(testdata("tflite/px4_x500_e2e_15088.tflite"));  // 12 tensors, 5 operators
  static SizedModel<12, 5> m;
  Error e;
  ASSERT_EQ(m.open(b.data(), b.size(), &e), Status::kOk) << e.message;
  EXPECT_EQ(m.max_tensors(), 12u);
  EXPECT_EQ(m.num_tensors(), 12u);
  EXPECT_LT(sizeof(SizedModel<12, 5>), sizeof(Model) / 4);
}

TEST(NnCapacity, TooManyTensorsIsRejectedNamingTheLimit) {
  const Bytes b = read_file(testdata("tflite/px4_x500_e2e_15088.tflite"));
  static SizedModel<11, 8> m;
  Error e;
  EXPECT_EQ(m.open(b.data(), b.size(), &e), Status::kTooLarge);
  EXPECT_NE(std::string(e.message).find("12 tensors"), std::string::npos) << e.message;
  EXPECT_NE(std::string(e.message).find("capacity is 11"), std::string::npos) << e.message;
  EXPECT_FALSE(m.ok());
}

TEST(NnCapacity, TooManyOperatorsIsRejectedNamingTheLimit) {
  const Bytes b = read_file(testdata("tflite/px4_x500_e2e_15088.tflite"));
  static SizedModel<16, 4> m;
  Error e;
  EXPECT_EQ(m.open(b.data(), b.size(), &e), Status::kTooLarge);
  EXPECT_NE(std::string(e.message).find("5 operators"), std::string::npos) << e.message;
  EXPECT_NE(std::string(e.message).find("capacity is 4"), std::string::npos) << e.message;
}

bool same_float(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Field by field: the prepared tables are what open() computed.
void expect_same_plan(const ModelBase& p, const ModelBase& m) {
  ASSERT_TRUE(p.ok());
  ASSERT_EQ(p.num_tensors(), m.num_tensors());
  ASSERT_EQ(p.num_operators(), m.num_operators());
  ASSERT_EQ(p.num_steps(), m.num_steps());
  EXPECT_EQ(p.arena_bytes(), m.arena_bytes());
  EXPECT_EQ(p.num_metadata(), m.num_metadata());
  EXPECT_STREQ(p.description(), m.description());
  for (size_t i = 0; i < m.num_tensors(); ++i) {
    const TensorInfo &a = p.tensor(i), &b = m.tensor(i);
    EXPECT_STREQ(a.name, b.name) << i;
    EXPECT_EQ(a.type, b.type) << i;
    ASSERT_EQ(a.rank, b.rank) << i;
    for (int d = 0; d < a.rank; ++d) EXPECT_EQ(a.dims[d], b.dims[d]) << i;
    EXPECT_EQ(a.num_elements, b.num_elements) << i;
    EXPECT_EQ(a.arena_offset, b.arena_offset) << i;
    EXPECT_EQ(a.is_constant(), b.is_constant()) << i;
    if (a.is_constant()) {
      EXPECT_EQ(std::memcmp(a.data, b.data, a.bytes), 0) << i;
    }
    EXPECT_EQ(a.num_scales, b.num_scales) << i;
    for (uint32_t c = 0; c < a.num_scales; ++c) {
      EXPECT_TRUE(same_float(a.scale_at(c), b.scale_at(c))) << i;
      EXPECT_EQ(a.zero_point_at(c), b.zero_point_at(c)) << i;
    }
  }
  for (size_t k = 0; k < m.num_steps(); ++k) {
    const detail::Step &a = p.step(k), &b = m.step(k);
    EXPECT_EQ(a.kind, b.kind) << k;
    EXPECT_EQ(a.run, b.run) << k;
    EXPECT_EQ(a.init, b.init) << k;
    EXPECT_EQ(a.a, b.a) << k;
    EXPECT_EQ(a.b, b.b) << k;
    EXPECT_EQ(a.c, b.c) << k;
    EXPECT_EQ(a.out, b.out) << k;
    EXPECT_EQ(a.n, b.n) << k;
    EXPECT_TRUE(same_float(a.lo, b.lo) && same_float(a.hi, b.hi) && same_float(a.scale, b.scale)) << k;
    EXPECT_EQ(a.qlo, b.qlo) << k;
    EXPECT_EQ(a.qhi, b.qhi) << k;
    EXPECT_EQ(a.persistent, b.persistent) << k;
  }
  for (size_t i = 0; i < m.num_metadata(); ++i) {
    EXPECT_STREQ(p.metadata(i).name, m.metadata(i).name);
    ASSERT_EQ(p.metadata(i).size, m.metadata(i).size);
    EXPECT_EQ(std::memcmp(p.metadata(i).data, m.metadata(i).data, m.metadata(i).size), 0);
  }
}

struct Case {
  const char* file;
  const ModelBase* prepared;
};

class NnPrepared : public ::testing::TestWithParam<Case> {};

TEST_P(NnPrepared, PlanAndOutputsEqualModelOpen) {
  const Bytes b = read_file(testdata(std::string("tflite/") + GetParam().file));
  Runner opened;
  ASSERT_EQ(opened.open(b.data(), b.size()), Status::kOk) << opened.error.message;
  const ModelBase& p = *GetParam().prepared;
  expect_same_plan(p, opened.model);

  alignas(16) static uint8_t arena[64 * 1024];
  Interpreter interp;
  Error e;
  ASSERT_EQ(interp.init(p, arena, sizeof arena, &e), Status::kOk) << e.message;
  const TensorInfo& in = p.input(0);
  const TensorInfo& out = p.output(0);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    for (uint32_t i = 0; i < in.num_elements; ++i) {
      if (in.type == TensorType::kFloat32) {
        const float v = std::uniform_real_distribution<float>(-2.f, 2.f)(rng);
        interp.input_f32(0)[i] = v;
        opened.interp.input_f32(0)[i] = v;
      } else {
        const int8_t v = int8_t(std::uniform_int_distribution<int>(-128, 127)(rng));
        interp.input_i8(0)[i] = v;
        opened.interp.input_i8(0)[i] = v;
      }
    }
    ASSERT_EQ(interp.invoke(), Status::kOk);
    ASSERT_EQ(opened.interp.invoke(), Status::kOk);
    ASSERT_EQ(std::memcmp(interp.output(0), opened.interp.output(0), out.bytes), 0) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, NnPrepared,
                         ::testing::Values(Case{"px4_x500_e2e_15088.tflite", &prepared_px4_x500},
                                           Case{"px4_fork_e2e_tanh_15248.tflite", &prepared_px4_fork_tanh},
                                           Case{"hello_world_int8.tflite", &prepared_hello_int8},
                                           Case{"hello_world_float.tflite", &prepared_hello_float}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

TEST(NnPrepared, IsAConstantNotReopenable) {
  // The whole prepared model is constant-initialized data; open() on a table-less model refuses.
  static_assert(std::is_trivially_destructible_v<ModelBase>);
  EXPECT_EQ(prepared_px4_x500.max_tensors(), 0u);
}

}  // namespace
}  // namespace nnfc::nn::test
