#include "learn/gemm.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "learn/gemm_kernel.h"

namespace nnfc::learn::gemm {

namespace {

struct Variant {
  int (*lanes)();
  void (*dense)(const detail::DenseArgs&);
  void (*dense_rowdot)(const detail::DenseArgs&);
  void (*outer)(const detail::OuterArgs&);
  void (*row_sums)(const float*, int, int, int, float*);
};

// This build has the variant and this CPU runs it.
bool runnable(Isa isa) {
  switch (isa) {
    case Isa::kGeneric:
      return true;
#if defined(NNFC_LEARN_HAVE_AVX2)
    case Isa::kAvx2:
      return sim::cpu_runs(isa);
#endif
#if defined(NNFC_LEARN_HAVE_AVX512)
    case Isa::kAvx512:
      return sim::cpu_runs(isa);
#endif
    default:
      return false;
  }
}

Variant variant(Isa isa) {
  switch (isa) {
#if defined(NNFC_LEARN_HAVE_AVX512)
    case Isa::kAvx512:
      return {&detail::avx512::lanes, &detail::avx512::dense, &detail::avx512::dense_rowdot,
              &detail::avx512::outer_accumulate, &detail::avx512::row_sums};
#endif
#if defined(NNFC_LEARN_HAVE_AVX2)
    case Isa::kAvx2:
      return {&detail::avx2::lanes, &detail::avx2::dense, &detail::avx2::dense_rowdot, &detail::avx2::outer_accumulate,
              &detail::avx2::row_sums};
#endif
    default:
      return {&detail::generic::lanes, &detail::generic::dense, &detail::generic::dense_rowdot,
              &detail::generic::outer_accumulate, &detail::generic::row_sums};
  }
}

Isa pick_isa() {
#if defined(NNFC_LEARN_HAVE_AVX512)
  return sim::pick_isa("NNFC_LEARN_GEMM", Isa::kAvx512);
#elif defined(NNFC_LEARN_HAVE_AVX2)
  return sim::pick_isa("NNFC_LEARN_GEMM", Isa::kAvx2);
#else
  return sim::pick_isa("NNFC_LEARN_GEMM", Isa::kGeneric);
#endif
}

const Variant& checked_variant(Isa isa) {
  static const Variant table[3] = {variant(Isa::kGeneric), variant(Isa::kAvx2), variant(Isa::kAvx512)};
  if (!runnable(isa)) throw std::invalid_argument(std::string("gemm: ISA path not available: ") + isa_name(isa));
  return table[static_cast<int>(isa)];
}

// Per-thread packing buffers (packed weights are tiny next to the batch, so repacking per call is cheap).
thread_local std::vector<float> t_pack, t_bias, t_out;

}  // namespace

Isa selected_isa() {
  static const Isa isa = pick_isa();
  return isa;
}

std::vector<Isa> runnable_isas() {
  std::vector<Isa> out;
  for (Isa isa : {Isa::kGeneric, Isa::kAvx2, Isa::kAvx512})
    if (runnable(isa)) out.push_back(isa);
  return out;
}

void dense(const float* A, int lda, bool trans_a, int m, int k, const float* X, int ldx, int n, const float* bias,
           bool relu, float* Y, int ldy, const float* gate) {
  dense(selected_isa(), A, lda, trans_a, m, k, X, ldx, n, bias, relu, Y, ldy, gate);
}

void dense(Isa isa, const float* A, int lda, bool trans_a, int m, int k, const float* X, int ldx, int n,
           const float* bias, bool relu, float* Y, int ldy, const float* gate) {
  if (m <= 0 || k <= 0 || n < 0 || ldx < k || ldy < m || lda < (trans_a ? k : m))
    throw std::invalid_argument("gemm::dense: bad shape or leading dimension");
  if (n == 0) return;
  const Variant& v = checked_variant(isa);
  const int W = v.lanes();
  auto op_a = [&](int r, int p) {
    return trans_a ? A[static_cast<std::size_t>(r) * lda + p] : A[static_cast<std::size_t>(p) * lda + r];
  };
  // Few rows (output layers): padding them to whole vectors would waste most lanes; one dot product per
  // output (k in vectors, plus a horizontal sum of about 2 log2(W) operations) is cheaper.
  const int vec_cost = (m + W - 1) / W * k;
  int log2w = 0;
  while ((1 << log2w) < W) ++log2w;
  const int dot_cost = m * ((k + W - 1) / W + 2 * log2w);
  if (dot_cost < vec_cost) {
    const int kp = (k + W - 1) / W * W;
    t_pack.assign(static_cast<std::size_t>(m) * kp, 0.f);
    for (int r = 0; r < m; ++r)
      for (int p = 0; p < k; ++p) t_pack[static_cast<std::size_t>(r) * kp + p] = op_a(r, p);
    v.dense_rowdot({t_pack.data(), kp, m, k, X, ldx, n, bias, relu, Y, ldy, gate});
    return;
  }
  const int mp = (m + W - 1) / W * W;
  // Pack op(A) column-major with zero-padded rows so the kernel's weight loads are whole vectors.
  t_pack.assign(static_cast<std::size_t>(mp) * k, 0.f);
  for (int p = 0; p < k; ++p) {
    float* dst = t_pack.data() + static_cast<std::size_t>(p) * mp;
    if (trans_a)
      for (int r = 0; r < m; ++r) dst[r] = op_a(r, p);
    else
      std::copy(A + static_cast<std::size_t>(p) * lda, A + static_cast<std::size_t>(p) * lda + m, dst);
  }
  const float* bp = nullptr;
  if (bias) {
    t_bias.assign(mp, 0.f);
    std::copy(bias, bias + m, t_bias.begin());
    bp = t_bias.data();
  }
  v.dense({t_pack.data(), mp, m, k, X, ldx, n, bp, relu, Y, ldy, gate});
}

void accumulate_outer(const float* D, int ldd, const float* A, int lda, int m, int k, int n, float* G, int ldg) {
  accumulate_outer(selected_isa(), D, ldd, A, lda, m, k, n, G, ldg);
}

void accumulate_outer(Isa isa, const float* D, int ldd, const float* A, int lda, int m, int k, int n, float* G,
                      int ldg) {
  if (m <= 0 || k <= 0 || n < 0 || ldd < m || lda < k || ldg < m)
    throw std::invalid_argument("gemm::accumulate_outer: bad shape or leading dimension");
  if (n == 0) return;
  const Variant& v = checked_variant(isa);
  if (m >= k) {
    v.outer({D, ldd, A, lda, m, k, n, G, ldg});
    return;
  }
  // Vectorize along the longer side: G^T (k x m) += A D^T into a scratch, then add it transposed.
  t_out.assign(static_cast<std::size_t>(k) * m, 0.f);
  v.outer({A, lda, D, ldd, k, m, n, t_out.data(), k});
  for (int p = 0; p < k; ++p)
    for (int r = 0; r < m; ++r) G[static_cast<std::size_t>(p) * ldg + r] += t_out[static_cast<std::size_t>(r) * k + p];
}

void row_sums(const float* D, int ldd, int m, int n, float* out) { row_sums(selected_isa(), D, ldd, m, n, out); }

void row_sums(Isa isa, const float* D, int ldd, int m, int n, float* out) {
  if (m <= 0 || n < 0 || ldd < m) throw std::invalid_argument("gemm::row_sums: bad shape or leading dimension");
  if (n == 0) return;
  checked_variant(isa).row_sums(D, ldd, m, n, out);
}

}  // namespace nnfc::learn::gemm
