// Observations and the host engine's outputs for the M7 policy test (generated at build time).
#pragma once

inline constexpr int kPolicyCases = 100, kPolicyInputs = 15, kPolicyOutputs = 4;
struct PolicyCase {
  float input[kPolicyInputs];
  float output[kPolicyOutputs];
};
extern const PolicyCase kX500[kPolicyCases];
extern const PolicyCase kForkTanh[kPolicyCases];
