// The GEMM kernels, compiled once per instruction set (NNFC_GEMM_NS names the variant, NNFC_GEMM_ISA picks
// the vector type: 512 = AVX-512F, 256 = AVX2+FMA, anything else = SSE2 on x86-64 or plain C++ elsewhere).
// Register-blocked tiles of MV vectors x NC columns; every output is one fixed-order chain over k (dense)
// or over the batch in fixed 64-column chunks (outer), so results never depend on buffer addresses.
// Only <immintrin.h> is included: no library inline functions get compiled with this TU's -m flags.
#include "learn/gemm_kernel.h"

#if NNFC_GEMM_ISA == 512 || NNFC_GEMM_ISA == 256 || defined(__SSE2__)
#include <immintrin.h>
#endif

namespace nnfc::learn::gemm::detail::NNFC_GEMM_NS {

namespace {

using idx = long;

#if NNFC_GEMM_ISA == 512
constexpr int W = 16, MR = 4;
using V = __m512;
using Mask = __mmask16;
inline Mask make_mask(int cnt) { return cnt >= W ? Mask(0xFFFF) : Mask((1u << cnt) - 1u); }
inline V zero() { return _mm512_setzero_ps(); }
inline V load(const float* p) { return _mm512_loadu_ps(p); }
inline V load(const float* p, Mask m) { return _mm512_maskz_loadu_ps(m, p); }
inline void store(float* p, V v) { _mm512_storeu_ps(p, v); }
inline void store(float* p, V v, Mask m) { _mm512_mask_storeu_ps(p, m, v); }
inline V bcast(const float* p) { return _mm512_set1_ps(*p); }
inline V fmadd(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
inline V add(V a, V b) { return _mm512_add_ps(a, b); }
// maskz forms here and in hsum: GCC 12 warns (maybe-uninitialized) on the plain intrinsics.
inline V relu(V a) { return _mm512_maskz_max_ps(Mask(0xFFFF), a, _mm512_setzero_ps()); }
// r where g > 0 else 0: the ReLU derivative written in terms of the post-activation g.
inline V gate(V r, V g) { return _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(g, _mm512_setzero_ps(), _CMP_GT_OQ), r); }
inline float hsum(V v) {
  const __m512d d = _mm512_castps_pd(v);
  const __m256 h = _mm256_add_ps(_mm256_castpd_ps(_mm512_maskz_extractf64x4_pd(0xFF, d, 0)),
                                 _mm256_castpd_ps(_mm512_maskz_extractf64x4_pd(0xFF, d, 1)));
  __m128 q = _mm_add_ps(_mm256_castps256_ps128(h), _mm256_extractf128_ps(h, 1));
  q = _mm_add_ps(q, _mm_movehl_ps(q, q));
  return _mm_cvtss_f32(_mm_add_ss(q, _mm_shuffle_ps(q, q, 1)));
}
constexpr int nr_for(int mv) { return mv >= 4 ? 6 : 8; }
#elif NNFC_GEMM_ISA == 256
constexpr int W = 8, MR = 2;
using V = __m256;
using Mask = __m256i;
inline Mask make_mask(int cnt) {
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(cnt), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}
inline V zero() { return _mm256_setzero_ps(); }
inline V load(const float* p) { return _mm256_loadu_ps(p); }
inline V load(const float* p, Mask m) { return _mm256_maskload_ps(p, m); }
inline void store(float* p, V v) { _mm256_storeu_ps(p, v); }
inline void store(float* p, V v, Mask m) { _mm256_maskstore_ps(p, m, v); }
inline V bcast(const float* p) { return _mm256_broadcast_ss(p); }
inline V fmadd(V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }
inline V add(V a, V b) { return _mm256_add_ps(a, b); }
inline V relu(V a) { return _mm256_max_ps(a, _mm256_setzero_ps()); }
inline V gate(V r, V g) { return _mm256_and_ps(r, _mm256_cmp_ps(g, _mm256_setzero_ps(), _CMP_GT_OQ)); }
inline float hsum(V v) {
  __m128 q = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  q = _mm_add_ps(q, _mm_movehl_ps(q, q));
  return _mm_cvtss_f32(_mm_add_ss(q, _mm_shuffle_ps(q, q, 1)));
}
constexpr int nr_for(int mv) { return mv >= 2 ? 6 : 8; }
#elif defined(__SSE2__)
constexpr int W = 4, MR = 2;
using V = __m128;
using Mask = int;  // valid lanes; no masked loads in SSE2, so partial vectors go through a small buffer
inline Mask make_mask(int cnt) { return cnt; }
inline V zero() { return _mm_setzero_ps(); }
inline V load(const float* p) { return _mm_loadu_ps(p); }
inline V load(const float* p, Mask m) {
  if (m >= W) return _mm_loadu_ps(p);
  float t[W] = {0.f, 0.f, 0.f, 0.f};
  for (int i = 0; i < m; ++i) t[i] = p[i];
  return _mm_loadu_ps(t);
}
inline void store(float* p, V v) { _mm_storeu_ps(p, v); }
inline void store(float* p, V v, Mask m) {
  if (m >= W) return _mm_storeu_ps(p, v);
  float t[W];
  _mm_storeu_ps(t, v);
  for (int i = 0; i < m; ++i) p[i] = t[i];
}
inline V bcast(const float* p) { return _mm_set1_ps(*p); }
inline V fmadd(V a, V b, V c) { return _mm_add_ps(_mm_mul_ps(a, b), c); }
inline V add(V a, V b) { return _mm_add_ps(a, b); }
inline V relu(V a) { return _mm_max_ps(a, _mm_setzero_ps()); }
inline V gate(V r, V g) { return _mm_and_ps(r, _mm_cmpgt_ps(g, _mm_setzero_ps())); }
inline float hsum(V v) {
  const __m128 q = _mm_add_ps(v, _mm_movehl_ps(v, v));
  return _mm_cvtss_f32(_mm_add_ss(q, _mm_shuffle_ps(q, q, 1)));
}
constexpr int nr_for(int) { return 4; }
#else
constexpr int W = 4, MR = 2;
struct V {
  float x[W];
};
using Mask = int;
inline Mask make_mask(int cnt) { return cnt; }
inline V zero() { return V{{0.f, 0.f, 0.f, 0.f}}; }
inline V load(const float* p, Mask m) {
  V v = zero();
  for (int i = 0; i < W && i < m; ++i) v.x[i] = p[i];
  return v;
}
inline V load(const float* p) { return load(p, W); }
inline void store(float* p, V v, Mask m) {
  for (int i = 0; i < W && i < m; ++i) p[i] = v.x[i];
}
inline void store(float* p, V v) { store(p, v, W); }
inline V bcast(const float* p) { return V{{*p, *p, *p, *p}}; }
inline V fmadd(V a, V b, V c) {
  for (int i = 0; i < W; ++i) c.x[i] += a.x[i] * b.x[i];
  return c;
}
inline V add(V a, V b) {
  for (int i = 0; i < W; ++i) a.x[i] += b.x[i];
  return a;
}
inline V relu(V a) {
  for (int i = 0; i < W; ++i) a.x[i] = a.x[i] > 0.f ? a.x[i] : 0.f;
  return a;
}
inline V gate(V r, V g) {
  for (int i = 0; i < W; ++i) r.x[i] = g.x[i] > 0.f ? r.x[i] : 0.f;
  return r;
}
inline float hsum(V v) { return (v.x[0] + v.x[2]) + (v.x[1] + v.x[3]); }
constexpr int nr_for(int) { return 4; }
#endif

// Dense: NC output columns starting at j0, MV vectors of rows starting at vector r0v. PART: the last
// vector is the matrix's partial one (stored under `last`).
template <int MV, int NC, bool PART>
void dense_tile(const DenseArgs& a, int r0v, int j0, Mask last) {
  const float* Ap = a.Ap + static_cast<idx>(r0v) * W;
  V acc[MV][NC];
#pragma GCC unroll 8
  for (int v = 0; v < MV; ++v) {
    const V b = a.bias ? load(a.bias + static_cast<idx>(r0v + v) * W) : zero();
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c) acc[v][c] = b;
  }
  const float* x = a.X + static_cast<idx>(j0) * a.ldx;
  for (int p = 0; p < a.k; ++p) {
    V w[MV];
#pragma GCC unroll 8
    for (int v = 0; v < MV; ++v) w[v] = load(Ap + static_cast<idx>(p) * a.mp + v * W);
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c) {
      const V xb = bcast(x + static_cast<idx>(c) * a.ldx + p);
#pragma GCC unroll 8
      for (int v = 0; v < MV; ++v) acc[v][c] = fmadd(w[v], xb, acc[v][c]);
    }
  }
#pragma GCC unroll 8
  for (int c = 0; c < NC; ++c) {
    float* y = a.Y + static_cast<idx>(j0 + c) * a.ldy + static_cast<idx>(r0v) * W;
#pragma GCC unroll 8
    for (int v = 0; v < MV; ++v) {
      V r = a.relu ? relu(acc[v][c]) : acc[v][c];
      const bool part = PART && v == MV - 1;
      if (a.gate) {
        const float* g = a.gate + (y - a.Y) + v * W;
        r = gate(r, part ? load(g, last) : load(g));
      }
      if (part)
        store(y + v * W, r, last);
      else
        store(y + v * W, r);
    }
  }
}

template <int MV, int C, bool PART>
void dense_tail(const DenseArgs& a, int r0v, int j0, int nc, Mask last) {
  if constexpr (C >= 1) {
    if (nc == C)
      dense_tile<MV, C, PART>(a, r0v, j0, last);
    else
      dense_tail<MV, C - 1, PART>(a, r0v, j0, nc, last);
  }
}

template <int MV, bool PART>
void dense_rows(const DenseArgs& a, int r0v, int j0, int j1, Mask last) {
  constexpr int NR = nr_for(MV);
  int j = j0;
  for (; j + NR <= j1; j += NR) dense_tile<MV, NR, PART>(a, r0v, j, last);
  dense_tail<MV, NR - 1, PART>(a, r0v, j, j1 - j, last);
}

template <bool PART>
void dense_rows_any(int mv, const DenseArgs& a, int r0v, int j0, int j1, Mask last) {
  switch (mv) {
    case 1:
      return dense_rows<1, PART>(a, r0v, j0, j1, last);
    case 2:
      return dense_rows<2, PART>(a, r0v, j0, j1, last);
#if NNFC_GEMM_ISA == 512
    case 3:
      return dense_rows<3, PART>(a, r0v, j0, j1, last);
    case 4:
      return dense_rows<4, PART>(a, r0v, j0, j1, last);
#endif
    default:
      return;
  }
}

// Outer: C[rows r0v.., cols c0..c0+NC) += P[rows, j0..j1) Q[cols, j0..j1)^T.
template <int MV, int NC, bool PART>
void outer_tile(const OuterArgs& a, int r0v, int c0, int j0, int j1, Mask last) {
  V acc[MV][NC];
#pragma GCC unroll 8
  for (int v = 0; v < MV; ++v)
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c) acc[v][c] = zero();
  for (int j = j0; j < j1; ++j) {
    const float* p = a.P + static_cast<idx>(j) * a.ldp + static_cast<idx>(r0v) * W;
    const float* q = a.Q + static_cast<idx>(j) * a.ldq + c0;
    V pv[MV];
#pragma GCC unroll 8
    for (int v = 0; v < MV; ++v) pv[v] = (PART && v == MV - 1) ? load(p + v * W, last) : load(p + v * W);
#pragma GCC unroll 8
    for (int c = 0; c < NC; ++c) {
      const V qb = bcast(q + c);
#pragma GCC unroll 8
      for (int v = 0; v < MV; ++v) acc[v][c] = fmadd(pv[v], qb, acc[v][c]);
    }
  }
#pragma GCC unroll 8
  for (int c = 0; c < NC; ++c) {
    float* cp = a.C + static_cast<idx>(c0 + c) * a.ldc + static_cast<idx>(r0v) * W;
#pragma GCC unroll 8
    for (int v = 0; v < MV; ++v) {
      if (PART && v == MV - 1)
        store(cp + v * W, add(load(cp + v * W, last), acc[v][c]), last);
      else
        store(cp + v * W, add(load(cp + v * W), acc[v][c]));
    }
  }
}

template <int MV, int C, bool PART>
void outer_tail(const OuterArgs& a, int r0v, int c0, int nc, int j0, int j1, Mask last) {
  if constexpr (C >= 1) {
    if (nc == C)
      outer_tile<MV, C, PART>(a, r0v, c0, j0, j1, last);
    else
      outer_tail<MV, C - 1, PART>(a, r0v, c0, nc, j0, j1, last);
  }
}

template <int MV, bool PART>
void outer_rows(const OuterArgs& a, int r0v, int j0, int j1, Mask last) {
  constexpr int NR = nr_for(MV);
  int c = 0;
  for (; c + NR <= a.N; c += NR) outer_tile<MV, NR, PART>(a, r0v, c, j0, j1, last);
  outer_tail<MV, NR - 1, PART>(a, r0v, c, a.N - c, j0, j1, last);
}

template <bool PART>
void outer_rows_any(int mv, const OuterArgs& a, int r0v, int j0, int j1, Mask last) {
  switch (mv) {
    case 1:
      return outer_rows<1, PART>(a, r0v, j0, j1, last);
    case 2:
      return outer_rows<2, PART>(a, r0v, j0, j1, last);
#if NNFC_GEMM_ISA == 512
    case 3:
      return outer_rows<3, PART>(a, r0v, j0, j1, last);
    case 4:
      return outer_rows<4, PART>(a, r0v, j0, j1, last);
#endif
    default:
      return;
  }
}

// Splits the row vectors into blocks of at most MR; the block holding the partial vector (if any) is last.
template <typename Fn>
void for_row_blocks(int rows, Fn&& fn) {
  const int nvec = (rows + W - 1) / W;
  const int tail = rows - (nvec - 1) * W;  // lanes used in the last vector, 1..W
  for (int v0 = 0; v0 < nvec; v0 += MR) {
    const int mv = nvec - v0 < MR ? nvec - v0 : MR;
    const bool last_block = v0 + mv == nvec;
    fn(v0, mv, last_block && tail < W, make_mask(last_block ? tail : W));
  }
}

constexpr int kDenseColChunk = 48;  // columns of X kept in L1 while every row block passes over them
constexpr int kOuterChunk = 64;     // batch columns of P and Q kept in L1 per pass

// out[r] += sum_j D[r, j], rows vectorized (last vector under `last`).
template <int MV, bool PART>
void row_sums_block(const float* D, int ldd, int n, float* out, Mask last) {
  V acc[MV];
#pragma GCC unroll 8
  for (int v = 0; v < MV; ++v) acc[v] = zero();
  for (int j = 0; j < n; ++j) {
    const float* d = D + static_cast<idx>(j) * ldd;
#pragma GCC unroll 8
    for (int v = 0; v < MV; ++v) acc[v] = add(acc[v], (PART && v == MV - 1) ? load(d + v * W, last) : load(d + v * W));
  }
#pragma GCC unroll 8
  for (int v = 0; v < MV; ++v) {
    if (PART && v == MV - 1)
      store(out + v * W, add(load(out + v * W, last), acc[v]), last);
    else
      store(out + v * W, add(load(out + v * W), acc[v]));
  }
}

template <bool PART>
void row_sums_any(int mv, const float* D, int ldd, int n, float* out, Mask last) {
  switch (mv) {
    case 1:
      return row_sums_block<1, PART>(D, ldd, n, out, last);
    case 2:
      return row_sums_block<2, PART>(D, ldd, n, out, last);
#if NNFC_GEMM_ISA == 512
    case 3:
      return row_sums_block<3, PART>(D, ldd, n, out, last);
    case 4:
      return row_sums_block<4, PART>(D, ldd, n, out, last);
#endif
    default:
      return;
  }
}

}  // namespace

int lanes() { return W; }

void dense_rowdot(const DenseArgs& a) {
  const int nk = a.mp / W;
  const Mask klast = make_mask(a.k - (nk - 1) * W);
  for (int j = 0; j < a.n; ++j) {
    const float* x = a.X + static_cast<idx>(j) * a.ldx;
    float* y = a.Y + static_cast<idx>(j) * a.ldy;
    for (int r = 0; r < a.m; ++r) {
      const float* w = a.Ap + static_cast<idx>(r) * a.mp;
      V s0 = zero(), s1 = zero();  // two chains over the k chunks, joined in a fixed order
      int c = 0;
      for (; c + 2 < nk; c += 2) {
        s0 = fmadd(load(w + c * W), load(x + c * W), s0);
        s1 = fmadd(load(w + (c + 1) * W), load(x + (c + 1) * W), s1);
      }
      for (; c < nk; ++c) s0 = fmadd(load(w + c * W), c + 1 == nk ? load(x + c * W, klast) : load(x + c * W), s0);
      float v = hsum(add(s0, s1)) + (a.bias ? a.bias[r] : 0.f);
      if (a.relu && !(v > 0.f)) v = 0.f;
      if (a.gate && !(a.gate[(y - a.Y) + r] > 0.f)) v = 0.f;
      y[r] = v;
    }
  }
}

void row_sums(const float* D, int ldd, int m, int n, float* out) {
  if (ldd == m && W % m == 0) {
    // Few rows, densely stored: sum whole vectors of the flat array (lane l holds row l % m), then fold.
    const idx total = static_cast<idx>(m) * n, nv = total / W;
    V acc[4] = {zero(), zero(), zero(), zero()};
    idx i = 0;
    for (; i + 4 <= nv; i += 4)
#pragma GCC unroll 4
      for (int u = 0; u < 4; ++u) acc[u] = add(acc[u], load(D + (i + u) * W));
    for (; i < nv; ++i) acc[0] = add(acc[0], load(D + i * W));
    float t[W];
    store(t, add(add(acc[0], acc[1]), add(acc[2], acc[3])));
    for (int l = 0; l < W; ++l) out[l % m] += t[l];
    for (idx e = nv * W; e < total; ++e) out[e % m] += D[e];
    return;
  }
  for_row_blocks(m, [&](int v0, int mv, bool part, Mask last) {
    if (part)
      row_sums_any<true>(mv, D + v0 * W, ldd, n, out + v0 * W, last);
    else
      row_sums_any<false>(mv, D + v0 * W, ldd, n, out + v0 * W, last);
  });
}

void dense(const DenseArgs& a) {
  for (int j0 = 0; j0 < a.n; j0 += kDenseColChunk) {
    const int j1 = a.n - j0 < kDenseColChunk ? a.n : j0 + kDenseColChunk;
    for_row_blocks(a.m, [&](int v0, int mv, bool part, Mask last) {
      if (part)
        dense_rows_any<true>(mv, a, v0, j0, j1, last);
      else
        dense_rows_any<false>(mv, a, v0, j0, j1, last);
    });
  }
}

void outer_accumulate(const OuterArgs& a) {
  for (int j0 = 0; j0 < a.n; j0 += kOuterChunk) {
    const int j1 = a.n - j0 < kOuterChunk ? a.n : j0 + kOuterChunk;
    for_row_blocks(a.M, [&](int v0, int mv, bool part, Mask last) {
      if (part)
        outer_rows_any<true>(mv, a, v0, j0, j1, last);
      else
        outer_rows_any<false>(mv, a, v0, j0, j1, last);
    });
  }
}

}  // namespace nnfc::learn::gemm::detail::NNFC_GEMM_NS
