// The dispatched GEMM kernels (every ISA path this CPU runs) against a plain double-precision reference
// on odd shapes: sizes that are not multiples of the vector width or the register tiles, padded leading
// dimensions (the padding must stay untouched), transposed weights, accumulation into existing values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "learn/gemm.h"

using namespace nnfc::learn;

namespace {

std::vector<float> random_vec(std::size_t n, std::mt19937_64& rng) {
  std::normal_distribution<float> d(0.f, 1.f);
  std::vector<float> v(n);
  for (float& x : v) x = d(rng);
  return v;
}

constexpr float kSentinel = 12345.f;

struct Shape {
  int m, k, n;
};
// Rows/inner sizes around 1, 4, 8, 16 (vector widths) and the tile heights; batches around the tile widths
// (6, 8) and the kernels' column chunks (48, 64).
const Shape kShapes[] = {{1, 1, 1},    {1, 64, 37},   {1, 17, 9},    {2, 100, 21}, {3, 5, 7},    {4, 32, 65},
                         {5, 15, 130}, {7, 9, 48},    {15, 17, 49},  {16, 16, 64}, {17, 3, 13},  {31, 33, 97},
                         {33, 64, 6},  {64, 15, 131}, {64, 64, 200}, {65, 7, 9},   {100, 40, 23}};

void check_dense(gemm::Isa isa, const Shape& s, bool trans, bool with_bias, bool relu, bool gated = false) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(s.m * 1000 + s.k * 10 + s.n));
  const int lda = (trans ? s.k : s.m) + 2, ldx = s.k + 1, ldy = s.m + 3;
  const int acols = trans ? s.m : s.k;
  const auto A = random_vec(static_cast<std::size_t>(lda) * acols, rng);
  const auto X = random_vec(static_cast<std::size_t>(ldx) * s.n, rng);
  const auto b = random_vec(s.m, rng);
  const auto G = random_vec(static_cast<std::size_t>(ldy) * s.n, rng);  // about half <= 0
  std::vector<float> Y(static_cast<std::size_t>(ldy) * s.n, kSentinel);
  gemm::dense(isa, A.data(), lda, trans, s.m, s.k, X.data(), ldx, s.n, with_bias ? b.data() : nullptr, relu, Y.data(),
              ldy, gated ? G.data() : nullptr);
  for (int j = 0; j < s.n; ++j) {
    for (int r = 0; r < s.m; ++r) {
      double ref = with_bias ? b[r] : 0.0, scale = with_bias ? std::abs(b[r]) : 0.0;
      for (int p = 0; p < s.k; ++p) {
        const double a = trans ? A[static_cast<std::size_t>(r) * lda + p] : A[static_cast<std::size_t>(p) * lda + r];
        const double x = X[static_cast<std::size_t>(j) * ldx + p];
        ref += a * x;
        scale += std::abs(a * x);
      }
      if (relu) ref = ref > 0 ? ref : 0;
      if (gated && !(G[static_cast<std::size_t>(j) * ldy + r] > 0.f)) ref = 0;
      ASSERT_NEAR(Y[static_cast<std::size_t>(j) * ldy + r], ref, 1e-6 * scale + 1e-7)
          << gemm::isa_name(isa) << " m=" << s.m << " k=" << s.k << " n=" << s.n << " r=" << r << " j=" << j;
    }
    for (int r = s.m; r < ldy; ++r)
      ASSERT_EQ(Y[static_cast<std::size_t>(j) * ldy + r], kSentinel) << gemm::isa_name(isa) << " wrote padding";
  }
}

void check_outer(gemm::Isa isa, const Shape& s) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(s.m * 7 + s.k * 13 + s.n));
  const int ldd = s.m + 1, lda = s.k + 2, ldg = s.m + 3;
  const auto D = random_vec(static_cast<std::size_t>(ldd) * s.n, rng);
  const auto A = random_vec(static_cast<std::size_t>(lda) * s.n, rng);
  auto G = random_vec(static_cast<std::size_t>(ldg) * s.k, rng);
  for (int p = 0; p < s.k; ++p)
    for (int r = s.m; r < ldg; ++r) G[static_cast<std::size_t>(p) * ldg + r] = kSentinel;
  const auto G0 = G;
  gemm::accumulate_outer(isa, D.data(), ldd, A.data(), lda, s.m, s.k, s.n, G.data(), ldg);
  for (int p = 0; p < s.k; ++p) {
    for (int r = 0; r < s.m; ++r) {
      double ref = G0[static_cast<std::size_t>(p) * ldg + r], scale = std::abs(ref);
      for (int j = 0; j < s.n; ++j) {
        const double t =
            static_cast<double>(D[static_cast<std::size_t>(j) * ldd + r]) * A[static_cast<std::size_t>(j) * lda + p];
        ref += t;
        scale += std::abs(t);
      }
      ASSERT_NEAR(G[static_cast<std::size_t>(p) * ldg + r], ref, 1e-6 * scale + 1e-7)
          << gemm::isa_name(isa) << " m=" << s.m << " k=" << s.k << " n=" << s.n << " r=" << r << " p=" << p;
    }
    for (int r = s.m; r < ldg; ++r)
      ASSERT_EQ(G[static_cast<std::size_t>(p) * ldg + r], kSentinel) << gemm::isa_name(isa) << " wrote padding";
  }
}

void check_row_sums(gemm::Isa isa, int m, int ldd, int n) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(m * 31 + ldd * 7 + n));
  const auto D = random_vec(static_cast<std::size_t>(ldd) * n, rng);
  auto out = random_vec(m + 1, rng);
  out[m] = kSentinel;
  const auto out0 = out;
  gemm::row_sums(isa, D.data(), ldd, m, n, out.data());
  for (int r = 0; r < m; ++r) {
    double ref = out0[r], scale = std::abs(ref);
    for (int j = 0; j < n; ++j) {
      ref += D[static_cast<std::size_t>(j) * ldd + r];
      scale += std::abs(D[static_cast<std::size_t>(j) * ldd + r]);
    }
    ASSERT_NEAR(out[r], ref, 1e-6 * scale + 1e-7) << gemm::isa_name(isa) << " m=" << m << " ldd=" << ldd << " n=" << n;
  }
  EXPECT_EQ(out[m], kSentinel) << gemm::isa_name(isa) << " wrote past the end";
}

}  // namespace

TEST(Gemm, GenericPathAlwaysRunnableAndSelectedOneListed) {
  const auto isas = gemm::runnable_isas();
  ASSERT_FALSE(isas.empty());
  EXPECT_EQ(isas.front(), gemm::Isa::kGeneric);
  bool found = false;
  for (auto i : isas) found |= i == gemm::selected_isa();
  EXPECT_TRUE(found) << gemm::isa_name(gemm::selected_isa());
}

TEST(Gemm, DenseMatchesReferenceOnOddShapes) {
  for (auto isa : gemm::runnable_isas())
    for (const auto& s : kShapes) {
      check_dense(isa, s, false, true, false);
      check_dense(isa, s, false, false, true);
      check_dense(isa, s, true, true, true);
      check_dense(isa, s, true, false, false);
      check_dense(isa, s, true, false, false, true);
      check_dense(isa, s, false, true, true, true);
    }
}

TEST(Gemm, OuterAccumulateMatchesReferenceOnOddShapes) {
  for (auto isa : gemm::runnable_isas())
    for (const auto& s : kShapes) check_outer(isa, s);
}

TEST(Gemm, RowSumsMatchReference) {
  // Densely stored few rows (the flat path when the width is a multiple of m) and the row-vector path.
  for (auto isa : gemm::runnable_isas())
    for (int m : {1, 2, 3, 4, 5, 8, 16, 17, 33, 64})
      for (int n : {1, 7, 67, 300}) {
        check_row_sums(isa, m, m, n);
        check_row_sums(isa, m, m + 3, n);
      }
}

TEST(Gemm, ResultsDoNotDependOnBufferAddresses) {
  // Same inputs at different offsets (alignments) give bitwise the same outputs on each path.
  std::mt19937_64 rng(5);
  const int m = 33, k = 17, n = 101;
  const auto A = random_vec(static_cast<std::size_t>(m) * k, rng);
  const auto X = random_vec(static_cast<std::size_t>(k) * n + 16, rng);
  const auto D = random_vec(static_cast<std::size_t>(m) * n + 16, rng);
  for (auto isa : gemm::runnable_isas()) {
    std::vector<float> y0, g0;
    for (int off = 0; off < 5; ++off) {
      std::vector<float> Xs(X.size() + off), Ds(D.size() + off), y(static_cast<std::size_t>(m) * n + off);
      std::copy(X.begin(), X.end(), Xs.begin() + off);
      std::copy(D.begin(), D.end(), Ds.begin() + off);
      gemm::dense(isa, A.data(), m, false, m, k, Xs.data() + off, k, n, A.data(), true, y.data() + off, m);
      std::vector<float> g(static_cast<std::size_t>(m) * k + off, 0.f);
      gemm::accumulate_outer(isa, Ds.data() + off, m, Xs.data() + off, k, m, k, n, g.data() + off, m);
      std::vector<float> yv(y.begin() + off, y.end()), gv(g.begin() + off, g.end());
      if (off == 0) {
        y0 = yv;
        g0 = gv;
      } else {
        EXPECT_EQ(yv, y0) << gemm::isa_name(isa) << " offset " << off;
        EXPECT_EQ(gv, g0) << gemm::isa_name(isa) << " offset " << off;
      }
    }
  }
}

TEST(Gemm, BadShapesAreRejected) {
  std::vector<float> buf(64, 0.f);
  EXPECT_THROW(gemm::dense(buf.data(), 2, false, 4, 2, buf.data(), 2, 2, nullptr, false, buf.data(), 4),
               std::invalid_argument);  // lda < m
  EXPECT_THROW(gemm::accumulate_outer(buf.data(), 4, buf.data(), 1, 4, 2, 2, buf.data(), 4),
               std::invalid_argument);  // lda < k
}
