// Float GEMMs for the MLP's tall-skinny shapes (layer sizes up to a few hundred, batches of thousands),
// column-major, with kernels for SSE2 / AVX2+FMA / AVX-512 picked at run time (the widest the CPU has;
// NNFC_LEARN_GEMM=generic|avx2|avx512 caps it, any other value is an error naming it). Same ISA path and
// shapes -> bitwise same results; paths differ in the last bits (FMA or not). Thread-safe: call from
// several threads at once.
#pragma once
#include <vector>

#include "sim/cpu_dispatch.h"

namespace nnfc::learn::gemm {

using Isa = sim::Isa;  // the host's one CPU-feature dispatcher (sim/cpu_dispatch.h)
using sim::isa_name;

// The path used when none is named; and every path this build has and this CPU runs (for tests).
Isa selected_isa();
std::vector<Isa> runnable_isas();

// Y(m x n, ldy) = act(op(A) X + bias), act = ReLU if relu else identity. op(A) is m x k: A itself
// (column-major, lda >= m) or, with trans_a, the transpose of a k x m column-major A (lda >= k).
// X is k x n (ldx >= k); bias has m entries or is null. gate is null or laid out like Y (ldy): outputs
// where gate <= 0 become 0 (the ReLU derivative, gate = the layer's post-activations).
void dense(const float* A, int lda, bool trans_a, int m, int k, const float* X, int ldx, int n, const float* bias,
           bool relu, float* Y, int ldy, const float* gate = nullptr);
void dense(Isa isa, const float* A, int lda, bool trans_a, int m, int k, const float* X, int ldx, int n,
           const float* bias, bool relu, float* Y, int ldy, const float* gate = nullptr);

// G(m x k, ldg) += D(m x n, ldd) A(k x n, lda)^T: the weight gradient of a layer over a batch.
void accumulate_outer(const float* D, int ldd, const float* A, int lda, int m, int k, int n, float* G, int ldg);
void accumulate_outer(Isa isa, const float* D, int ldd, const float* A, int lda, int m, int k, int n, float* G,
                      int ldg);

// out[r] += sum_j D[r, j] for r < m (ldd >= m): the bias gradient.
void row_sums(const float* D, int ldd, int m, int n, float* out);
void row_sums(Isa isa, const float* D, int ldd, int m, int n, float* out);

}  // namespace nnfc::learn::gemm
