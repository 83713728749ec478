// The AVX2 gather kernel: a 256-bit register holds two rows' (even, odd)
// sums, lanes (A_s, A_t, B_s, B_t), and b_j, b_j+1 broadcast to both halves,
// so each lane makes gatherRow's own products and sums in gatherRow's order.
// Eight rows per pass: every load of b serves eight rows. The functions are
// compiled for AVX2 alone (no FMA: a fused multiply-add rounds once, not
// twice) and run only where the CPU reports AVX2.
#include "radiosity/gather_kernels.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define PENUMBRA_GATHER_AVX2 1
#endif

namespace penumbra::detail {

#if defined(PENUMBRA_GATHER_AVX2)
namespace {

/// F_r[j], F_r[j+1] of rows r and r + 1 as doubles, (r_j, r_j+1, (r+1)_j, (r+1)_j+1).
__attribute__((target("avx2"))) inline __m256d pairAt(const float* rowA, const float* rowB, std::size_t j) {
  const __m128 a = _mm_castsi128_ps(_mm_loadu_si64(rowA + j));
  return _mm256_cvtps_pd(_mm_loadh_pi(a, reinterpret_cast<const __m64*>(rowB + j)));
}

/// 2 * Pairs rows from `rows`, sums in the lanes described above.
template <int Pairs>
__attribute__((target("avx2"))) void gatherPass(const float* const* rows, const GatherInput& in, DVec3* out) {
  const double *b0 = in.b[0], *b1 = in.b[1], *b2 = in.b[2];
  const std::size_t n = in.n;
  __m256d acc[Pairs][3];
  for (auto& pair : acc)
    for (__m256d& a : pair) a = _mm256_setzero_pd();
  std::size_t j = 0;
  // Four columns a step: one 128-bit load per row gives two column pairs.
  // Once a cache line, a prefetch of each row's line kPrefetchAhead ahead.
  for (; j + 3 < n; j += 4) {
    const __m256d v0 = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(b0 + j));
    const __m256d v1 = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(b1 + j));
    const __m256d v2 = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(b2 + j));
    const __m256d w0 = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(b0 + j + 2));
    const __m256d w1 = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(b1 + j + 2));
    const __m256d w2 = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(b2 + j + 2));
    if (j % 16 == 0 && j + kPrefetchAhead < n)
      for (int r = 0; r < 2 * Pairs; ++r)
        _mm_prefetch(reinterpret_cast<const char*>(rows[r] + j + kPrefetchAhead), _MM_HINT_T0);
    for (int p = 0; p < Pairs; ++p) {
      const __m128 ra = _mm_loadu_ps(rows[2 * p] + j), rb = _mm_loadu_ps(rows[2 * p + 1] + j);
      const __m256d lo = _mm256_cvtps_pd(_mm_movelh_ps(ra, rb));  // columns j, j + 1
      const __m256d hi = _mm256_cvtps_pd(_mm_movehl_ps(rb, ra));  // columns j + 2, j + 3
      acc[p][0] = _mm256_add_pd(acc[p][0], _mm256_mul_pd(lo, v0));
      acc[p][1] = _mm256_add_pd(acc[p][1], _mm256_mul_pd(lo, v1));
      acc[p][2] = _mm256_add_pd(acc[p][2], _mm256_mul_pd(lo, v2));
      acc[p][0] = _mm256_add_pd(acc[p][0], _mm256_mul_pd(hi, w0));
      acc[p][1] = _mm256_add_pd(acc[p][1], _mm256_mul_pd(hi, w1));
      acc[p][2] = _mm256_add_pd(acc[p][2], _mm256_mul_pd(hi, w2));
    }
  }
  if (j + 1 < n) {
    const __m256d v0 = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(b0 + j));
    const __m256d v1 = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(b1 + j));
    const __m256d v2 = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(b2 + j));
    for (int p = 0; p < Pairs; ++p) {
      const __m256d f = pairAt(rows[2 * p], rows[2 * p + 1], j);
      acc[p][0] = _mm256_add_pd(acc[p][0], _mm256_mul_pd(f, v0));
      acc[p][1] = _mm256_add_pd(acc[p][1], _mm256_mul_pd(f, v1));
      acc[p][2] = _mm256_add_pd(acc[p][2], _mm256_mul_pd(f, v2));
    }
    j += 2;
  }
  for (int p = 0; p < Pairs; ++p) {
    alignas(32) double sum[3][4];
    for (int c = 0; c < 3; ++c) _mm256_store_pd(sum[c], acc[p][c]);
    for (int r = 0; r < 2; ++r) {
      double* lanes[3] = {sum[0] + 2 * r, sum[1] + 2 * r, sum[2] + 2 * r};
      if (j < n) {
        const double fij = rows[2 * p + r][j];
        for (int c = 0; c < 3; ++c) lanes[c][0] += fij * in.b[c][j];
      }
      out[2 * p + r] = DVec3(lanes[0][0] + lanes[0][1], lanes[1][0] + lanes[1][1], lanes[2][0] + lanes[2][1]);
    }
  }
}

constexpr int kRowsPerPass = 8;

}  // namespace

void gatherRowsAvx2(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out) {
  std::size_t i = begin;
  const float* rows[kRowsPerPass];
  for (; i + kRowsPerPass <= end; i += kRowsPerPass) {
    for (int r = 0; r < kRowsPerPass; ++r) rows[r] = in.f + (i + r) * in.n;
    gatherPass<kRowsPerPass / 2>(rows, in, out + (i - begin));
  }
  for (; i + 2 <= end; i += 2) {
    for (int r = 0; r < 2; ++r) rows[r] = in.f + (i + r) * in.n;
    gatherPass<1>(rows, in, out + (i - begin));
  }
  gatherRowsScalar(in, i, end, out + (i - begin));
}

#else

void gatherRowsAvx2(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out) {
  gatherRowsScalar(in, begin, end, out);
}

#endif

}  // namespace penumbra::detail
