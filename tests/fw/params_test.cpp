#include <gtest/gtest.h>

#include <cmath>

#include "core/params.h"

namespace nnfc {
namespace {
using core::ParamResult;
using core::ParamType;

constexpr core::ParamDef kA[] = {
    {"MPC_XY_P", ParamType::Float, 0.95f, 0.f, 2.f, "1/s", "gain"},
    {"NN_TEST_CLK", ParamType::Int32, 1.f, 0.f, 1.f, "", "flag"},
};
constexpr core::ParamDef kSameShared[] = {{"MPC_XY_P", ParamType::Float, 0.95f, 0.f, 2.f, "1/s", "gain"}};
constexpr core::ParamDef kClash[] = {{"MPC_XY_P", ParamType::Float, 0.5f, 0.f, 2.f, "1/s", "other"}};
constexpr core::ParamDef kBadDefault[] = {{"BAD_DEF", ParamType::Float, 3.f, 0.f, 2.f, "", ""}};
constexpr core::ParamDef kLongName[] = {{"A_NAME_LONGER_THAN_16", ParamType::Float, 0.f, 0.f, 1.f, "", ""}};

TEST(Params, DefaultsAndSetByName) {
  core::Params p;
  ASSERT_EQ(p.add(kA), ParamResult::Ok);
  int i = p.find("MPC_XY_P");
  ASSERT_GE(i, 0);
  EXPECT_FLOAT_EQ(p.get(i), 0.95f);
  EXPECT_TRUE(p.is_default(i));
  uint32_t g = p.generation();
  EXPECT_EQ(p.set("MPC_XY_P", 1.5f), ParamResult::Ok);
  EXPECT_FLOAT_EQ(p.get(i), 1.5f);
  EXPECT_GT(p.generation(), g);
  p.reset_to_defaults();
  EXPECT_FLOAT_EQ(p.get(i), 0.95f);
}

TEST(Params, RefusalsSayWhy) {
  core::Params p;
  ASSERT_EQ(p.add(kA), ParamResult::Ok);
  const uint32_t g = p.generation();
  EXPECT_EQ(p.set("MPC_XY_P", 2.5f), ParamResult::OutOfRange);
  EXPECT_EQ(p.set("MPC_XY_P", -0.1f), ParamResult::OutOfRange);
  EXPECT_EQ(p.set("MPC_XY_P", NAN), ParamResult::NotFinite);
  EXPECT_EQ(p.set("NN_TEST_CLK", 0.5f), ParamResult::NotInteger);
  EXPECT_EQ(p.set("NO_SUCH", 1.f), ParamResult::UnknownName);
  EXPECT_EQ(p.generation(), g);  // nothing changed
  EXPECT_FLOAT_EQ(p.get(p.find("MPC_XY_P")), 0.95f);
  EXPECT_STREQ(core::to_string(ParamResult::OutOfRange), "value out of range");
  EXPECT_EQ(p.set("NN_TEST_CLK", 0.f), ParamResult::Ok);
  EXPECT_EQ(p.get_int(p.find("NN_TEST_CLK")), 0);
}

TEST(Params, SharedDefinitionsAndClashes) {
  core::Params p;
  ASSERT_EQ(p.add(kA), ParamResult::Ok);
  EXPECT_EQ(p.add(kSameShared), ParamResult::Ok);  // identical: shared, not duplicated
  EXPECT_EQ(p.count(), 2);
  EXPECT_EQ(p.add(kClash), ParamResult::Duplicate);
  EXPECT_EQ(p.add(kBadDefault), ParamResult::BadDefinition);
  EXPECT_EQ(p.add(kLongName), ParamResult::BadDefinition);
  EXPECT_EQ(p.count(), 2);
}

}  // namespace
}  // namespace nnfc
