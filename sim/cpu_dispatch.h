// The one CPU-feature dispatcher of the host side: which instruction-set variant of a kernel to run
// (sim/'s step kernel, learn/'s GEMM), the widest that the build has and the CPU runs, capped by an
// environment variable (NNFC_SIM_KERNEL, NNFC_LEARN_GEMM). A value other than generic, avx2 or avx512 is
// an error naming the variable and the value. Header-only; host only.
#pragma once
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace nnfc::sim {

enum class Isa { kGeneric = 0, kAvx2 = 1, kAvx512 = 2 };  // ordered: a wider ISA compares greater

inline const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::kAvx512:
      return "avx512";
    case Isa::kAvx2:
      return "avx2";
    default:
      return "generic";
  }
}

// Whether this CPU runs code built for `isa`: AVX2 with FMA; AVX-512 F, VL and DQ.
inline bool cpu_runs(Isa isa) {
#if defined(__x86_64__) || defined(__i386__)
  switch (isa) {
    case Isa::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case Isa::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq");
    default:
      return true;
  }
#else
  return isa == Isa::kGeneric;
#endif
}

// The cap that environment variable `var` names: unset or empty means none (avx512). Throws
// std::invalid_argument naming the variable and its value for anything but generic, avx2 or avx512.
inline Isa isa_cap(const char* var) {
  const char* v = std::getenv(var);
  if (!v || !*v || std::strcmp(v, "avx512") == 0) return Isa::kAvx512;
  if (std::strcmp(v, "avx2") == 0) return Isa::kAvx2;
  if (std::strcmp(v, "generic") == 0) return Isa::kGeneric;
  throw std::invalid_argument(std::string(var) + "='" + v + "': unknown value (expected generic, avx2 or avx512)");
}

// The widest ISA up to `widest_built` (the widest variant this build has) and the cap of `var` that this
// CPU runs. Reads the environment on every call.
inline Isa pick_isa(const char* var, Isa widest_built) {
  const Isa cap = isa_cap(var);
  const Isa limit = static_cast<int>(cap) < static_cast<int>(widest_built) ? cap : widest_built;
  for (Isa isa : {Isa::kAvx512, Isa::kAvx2})
    if (static_cast<int>(isa) <= static_cast<int>(limit) && cpu_runs(isa)) return isa;
  return Isa::kGeneric;
}

}  // namespace nnfc::sim
