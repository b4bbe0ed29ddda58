// Internal: the GEMM kernel variants, one per instruction set (learn/gemm_kernel.cpp compiled once per
// variant with its own -m flags, into its own namespace). Variant code sees raw pointers only, no Eigen
// and no inline library templates, so nothing compiled for a wider ISA can leak into other TUs.
#pragma once

namespace nnfc::learn::gemm::detail {

// dense:        Y(m x n, ldy) = act(Ap X + bias). Ap is the left factor packed column-major with its rows
//               zero padded to mp (a multiple of lanes()); bias is null or mp floats, zero padded.
// dense_rowdot: the same product for very few rows, one dot product per output: Ap is row-major m x mp
//               (each row zero padded to mp, a multiple of lanes()); bias is null or m floats.
// X is k x n (ldx). gate is null or laid out like Y: outputs where gate <= 0 become 0 (ReLU derivative).
struct DenseArgs {
  const float* Ap;
  int mp, m, k;
  const float* X;
  int ldx, n;
  const float* bias;
  bool relu;
  float* Y;
  int ldy;
  const float* gate;
};
// outer_accumulate: C(M x N, ldc) += P(M x n, ldp) Q(N x n, ldq)^T.
struct OuterArgs {
  const float* P;
  int ldp;
  const float* Q;
  int ldq, M, N, n;
  float* C;
  int ldc;
};
// row_sums: out[r] += sum_j D[r, j] (a bias gradient).

#define NNFC_DECLARE_GEMM_VARIANT(ns)                               \
  namespace ns {                                                    \
  int lanes();                                                      \
  void dense(const DenseArgs& a);                                   \
  void dense_rowdot(const DenseArgs& a);                            \
  void outer_accumulate(const OuterArgs& a);                        \
  void row_sums(const float* D, int ldd, int m, int n, float* out); \
  }
NNFC_DECLARE_GEMM_VARIANT(generic)
NNFC_DECLARE_GEMM_VARIANT(avx2)
NNFC_DECLARE_GEMM_VARIANT(avx512)
#undef NNFC_DECLARE_GEMM_VARIANT

}  // namespace nnfc::learn::gemm::detail
