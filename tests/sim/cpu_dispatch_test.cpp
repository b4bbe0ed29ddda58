// sim/cpu_dispatch.h, the host's one CPU-feature dispatcher (sim/'s step kernel, learn/'s GEMM): the cap
// an environment variable names, and a bad value as an error naming the variable and the value.
#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "sim/batch.h"
#include "sim/cpu_dispatch.h"

using nnfc::sim::Isa;
namespace sim = nnfc::sim;

namespace {
constexpr const char* kVar = "NNFC_TEST_CPU_DISPATCH";
struct Env {
  explicit Env(const char* value) { setenv(kVar, value, 1); }
  ~Env() { unsetenv(kVar); }
};
}  // namespace

TEST(CpuDispatch, CapFromTheEnvironment) {
  unsetenv(kVar);
  EXPECT_EQ(sim::isa_cap(kVar), Isa::kAvx512);  // unset: no cap
  {
    Env e("");
    EXPECT_EQ(sim::isa_cap(kVar), Isa::kAvx512);
  }
  {
    Env e("generic");
    EXPECT_EQ(sim::isa_cap(kVar), Isa::kGeneric);
    EXPECT_EQ(sim::pick_isa(kVar, Isa::kAvx512), Isa::kGeneric);
  }
  {
    Env e("avx2");
    EXPECT_EQ(sim::isa_cap(kVar), Isa::kAvx2);
    EXPECT_NE(sim::pick_isa(kVar, Isa::kAvx512), Isa::kAvx512);
  }
  {
    Env e("avx512");
    EXPECT_EQ(sim::isa_cap(kVar), Isa::kAvx512);
  }
}

TEST(CpuDispatch, PicksTheWidestTheCpuRunsWithinTheBuild) {
  unsetenv(kVar);
  const Isa widest = sim::cpu_runs(Isa::kAvx512) ? Isa::kAvx512
                     : sim::cpu_runs(Isa::kAvx2) ? Isa::kAvx2
                                                 : Isa::kGeneric;
  EXPECT_EQ(sim::pick_isa(kVar, Isa::kAvx512), widest);
  EXPECT_EQ(sim::pick_isa(kVar, Isa::kGeneric), Isa::kGeneric);  // a build with the generic variant only
  EXPECT_TRUE(sim::cpu_runs(Isa::kGeneric));
  EXPECT_STREQ(sim::isa_name(Isa::kGeneric), "generic");
  EXPECT_STREQ(sim::isa_name(Isa::kAvx2), "avx2");
  EXPECT_STREQ(sim::isa_name(Isa::kAvx512), "avx512");
}

TEST(CpuDispatch, BadValueIsAnErrorNamingVariableAndValue) {
  Env e("avx9000");
  try {
    sim::pick_isa(kVar, Isa::kAvx512);
    FAIL() << "no error";
  } catch (const std::invalid_argument& ex) {
    EXPECT_EQ(std::string(ex.what()),
              std::string(kVar) + "='avx9000': unknown value (expected generic, avx2 or avx512)");
  }
}

TEST(CpuDispatch, SimKernelRefusesABadValue) {
  setenv("NNFC_SIM_KERNEL", "sse9", 1);
  EXPECT_THROW(sim::step_kernel_name(), std::invalid_argument);
  unsetenv("NNFC_SIM_KERNEL");
  EXPECT_NO_THROW(sim::step_kernel_name());
}
