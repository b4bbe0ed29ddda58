// Internal: the GEMM kernel variants, one per instruction set (learn/gemm_kernel.cpp compiled once per
// variant with its own -m flags, into its own namespace). Variant code sees raw pointers only, no Eigen
// and no inline library templates, so nothing compiled for a wider ISA can leak into other TUs.
#pragma once

namespace nnfc::learn::gemm::detail {

// Y(m x n, ldy) = act(Ap X + bias): Ap is the left factor packed column-major with its rows padded with
// zeros to mp = a multiple of lanes(); bias (mp floats, zero padded) may be null; X is k x n (ldx).
struct DenseArgs {
  const float* Ap;
  int mp, m, k;
  const float* X;
  int ldx, n;
  const float* bias;
  bool relu;
  float* Y;
  int ldy;
};
// C(M x N, ldc) += P(M x n, ldp) Q(N x n, ldq)^T.
struct OuterArgs {
  const float* P;
  int ldp;
  const float* Q;
  int ldq, M, N, n;
  float* C;
  int ldc;
};

#define NNFC_DECLARE_GEMM_VARIANT(ns)    \
  namespace ns {                         \
  int lanes();                           \
  void dense(const DenseArgs& a);        \
  void outer_accumulate(const OuterArgs& a); \
  }
NNFC_DECLARE_GEMM_VARIANT(generic)
NNFC_DECLARE_GEMM_VARIANT(avx2)
NNFC_DECLARE_GEMM_VARIANT(avx512)
#undef NNFC_DECLARE_GEMM_VARIANT

}  // namespace nnfc::learn::gemm::detail
