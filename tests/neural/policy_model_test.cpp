// Which models the neural module accepts, and the action spec it reads from their metadata.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "export/policy_spec.h"
#include "modules/neural_control/default_policy.h"
#include "modules/neural_control/policy_model.h"
#include "policies.h"

namespace nc = nnfc::neural_control;
namespace nt = nnfc::neural_test;

namespace {
const char* check(const nt::AlignedBlob& b, nc::PolicyInfo* info, std::string* detail = nullptr) {
  static nnfc::nn::Model model;  // large: not on the stack
  nnfc::nn::Error err;
  EXPECT_EQ(model.open(b.data, b.size, &err), nnfc::nn::Status::kOk) << err.message;
  char text[160];
  const char* why = nc::check_policy_model(model, info, text, sizeof text);
  if (detail) *detail = text;
  return why;
}
}  // namespace

TEST(NeuralPolicyModel, Px4X500PolicyFitsWithDefaultSpec) {
  nt::AlignedBlob b = nt::read_file(nt::px4_x500_policy_path());
  nc::PolicyInfo info;
  info.thrust = {5.f, 6.f};
  EXPECT_EQ(check(b, &info), nullptr);
  EXPECT_FALSE(info.spec_from_metadata);
  EXPECT_EQ(info.thrust.t_min_n, 0.f);
  EXPECT_EQ(info.thrust.t_max_n, 8.f);
}

TEST(NeuralPolicyModel, SpecReadFromNnfcMetadata) {
  nnfc::exporter::PolicySpec spec = nnfc::exporter::x500_policy_spec();
  spec.thrust_min_n = 0.5;
  spec.thrust_max_n = 6.25;
  spec.rate_hz = 250;
  nt::AlignedBlob b = nt::constant_policy({0, 0, 0, 0}, &spec);
  nc::PolicyInfo info;
  EXPECT_EQ(check(b, &info), nullptr);
  EXPECT_TRUE(info.spec_from_metadata);
  EXPECT_FLOAT_EQ(info.thrust.t_min_n, 0.5f);
  EXPECT_FLOAT_EQ(info.thrust.t_max_n, 6.25f);
  EXPECT_FLOAT_EQ(info.rate_hz, 250.f);
  EXPECT_FLOAT_EQ(info.extf_k, 0.f) << "no lean declared";
  spec.extf_k = 7.5;
  nt::AlignedBlob lean = nt::constant_policy({0, 0, 0, 0}, &spec);
  EXPECT_EQ(check(lean, &info), nullptr);
  EXPECT_FLOAT_EQ(info.extf_k, 7.5f) << "the lean into the external force it was trained with";
  EXPECT_FLOAT_EQ(info.extf_tilt, 0.f) << "no tilt declared";
  spec.extf_tilt = 0.75;
  nt::AlignedBlob tilt = nt::constant_policy({0, 0, 0, 0}, &spec);
  EXPECT_EQ(check(tilt, &info), nullptr);
  EXPECT_FLOAT_EQ(info.extf_tilt, 0.75f) << "the tilt into the external force it was trained with";
}

TEST(NeuralPolicyModel, WrongShapesRefusedWithNumbers) {
  std::string detail;
  nc::PolicyInfo info;
  EXPECT_NE(check(nt::shaped_policy(12, 4), &info, &detail), nullptr);
  EXPECT_NE(detail.find("input"), std::string::npos) << detail;
  EXPECT_NE(detail.find("12"), std::string::npos) << detail;
  EXPECT_NE(detail.find("15"), std::string::npos) << detail;
  EXPECT_NE(check(nt::shaped_policy(15, 3), &info, &detail), nullptr);
  EXPECT_NE(detail.find("output"), std::string::npos) << detail;
  EXPECT_NE(detail.find("3"), std::string::npos) << detail;
  // TFLite's hello world: 1 -> 1.
  EXPECT_NE(check(nt::read_file(std::string(NNFC_TESTDATA) + "/tflite/hello_world_float.tflite"), &info, &detail),
            nullptr);
  EXPECT_NE(detail.find("input"), std::string::npos) << detail;
}

TEST(NeuralPolicyModel, QuantizedIoRefused) {
  nt::AlignedBlob b = nt::read_file(std::string(NNFC_TESTDATA) + "/tflite/hello_world_int8.tflite");
  std::string detail;
  nc::PolicyInfo info;
  EXPECT_NE(check(b, &info, &detail), nullptr);
  EXPECT_NE(detail.find("float32"), std::string::npos) << detail;
}

TEST(NeuralPolicyModel, JsonNumber) {
  const char* j = R"({"a": 1, "thrust": {"t_min_n": -0.25, "t_max_n":8e0}, "x": "t_max_n", "big": 1.5E+3})";
  float v = 0;
  ASSERT_TRUE(nc::json_number(j, strlen(j), "t_min_n", &v));
  EXPECT_FLOAT_EQ(v, -0.25f);
  ASSERT_TRUE(nc::json_number(j, strlen(j), "t_max_n", &v));
  EXPECT_FLOAT_EQ(v, 8.f);
  ASSERT_TRUE(nc::json_number(j, strlen(j), "big", &v));
  EXPECT_FLOAT_EQ(v, 1500.f);
  EXPECT_FALSE(nc::json_number(j, strlen(j), "missing", &v));
  const char* s = R"({"t_max_n": "8"})";
  EXPECT_FALSE(nc::json_number(s, strlen(s), "t_max_n", &v));
  // Bounded by size: the key lies past the end.
  EXPECT_FALSE(nc::json_number(j, 10, "t_min_n", &v));
}

TEST(NeuralPolicyModel, DefaultPolicyCompiledInIsAVerifiedPolicy) {
  nc::PolicyBlob p = nc::default_policy();
  ASSERT_GT(p.size, 0u) << "no default policy compiled in";
  EXPECT_EQ(reinterpret_cast<uintptr_t>(p.data) % 16, 0u);
  EXPECT_EQ(std::memcmp(p.data + 4, "TFL3", 4), 0);
  static nnfc::nn::Model model;
  nnfc::nn::Error err;
  ASSERT_EQ(model.open(p.data, p.size, &err), nnfc::nn::Status::kOk) << err.message;
  nc::PolicyInfo info;
  EXPECT_EQ(nc::check_policy_model(model, &info), nullptr);
}
