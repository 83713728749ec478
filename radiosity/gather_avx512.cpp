// The AVX-512 gather kernel: a 512-bit register holds four rows' (even, odd)
// sums, lanes (A_s, A_t, B_s, B_t, C_s, C_t, D_s, D_t), with b_j, b_j+1
// broadcast to every 128-bit quarter, so each lane makes gatherRow's own
// products and sums in gatherRow's order. Eight rows per pass. Compiled for
// AVX-512F function by function; the file is built with -ffp-contract=off
// (radiosity/CMakeLists.txt) since AVX-512F has fused multiply-adds, which
// round once where gatherRow rounds twice.
#include "radiosity/gather_kernels.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define PENUMBRA_GATHER_AVX512 1
#endif

namespace penumbra::detail {

#if defined(PENUMBRA_GATHER_AVX512)
namespace {

#define PENUMBRA_AVX512 __attribute__((target("avx512f")))

// The maskz_ forms with all lanes set compile to the plain instructions; the
// plain intrinsics start from _mm512_undefined_*, which GCC 12 reports as
// maybe-uninitialized (-Werror) once inlined into a target function.

/// (b_j, b_j+1) in every quarter.
PENUMBRA_AVX512 inline __m512d broadcastPair(const double* b) {
  return _mm512_castps_pd(_mm512_maskz_broadcast_f32x4(0xffff, _mm_castpd_ps(_mm_loadu_pd(b))));
}

/// Columns j, j + 1 of rows A-D as doubles, (A_j, A_j+1, B_j, ..., D_j+1).
PENUMBRA_AVX512 inline __m512d quadAt(const float* const* rows, std::size_t j) {
  auto pair = [&](int r) {
    const __m128 a = _mm_castsi128_ps(_mm_loadu_si64(rows[r] + j));
    return _mm_loadh_pi(a, reinterpret_cast<const __m64*>(rows[r + 1] + j));
  };
  return _mm512_maskz_cvtps_pd(0xff, _mm256_insertf128_ps(_mm256_castps128_ps256(pair(0)), pair(2), 1));
}

/// 4 * Quads rows from `rows`.
template <int Quads>
PENUMBRA_AVX512 void gatherPass(const float* const* rows, const GatherInput& in, DVec3* out) {
  const double *b0 = in.b[0], *b1 = in.b[1], *b2 = in.b[2];
  const std::size_t n = in.n;
  __m512d acc[Quads][3];
  for (auto& quad : acc)
    for (__m512d& a : quad) a = _mm512_setzero_pd();
  std::size_t j = 0;
  // Four columns a step: 128-bit loads of rows A, B and (in the upper half) C,
  // D, then one shuffle each for columns j, j + 1 and j + 2, j + 3; once a
  // cache line (16 floats), a prefetch of each row's line kPrefetchAhead ahead.
  for (; j + 3 < n; j += 4) {
    const __m512d v0 = broadcastPair(b0 + j), v1 = broadcastPair(b1 + j), v2 = broadcastPair(b2 + j);
    const __m512d w0 = broadcastPair(b0 + j + 2), w1 = broadcastPair(b1 + j + 2), w2 = broadcastPair(b2 + j + 2);
    for (int q = 0; q < Quads; ++q) {
      const float* const* r = rows + 4 * q;
      if (j % 16 == 0 && j + kPrefetchAhead < n)
        for (int k = 0; k < 4; ++k) _mm_prefetch(reinterpret_cast<const char*>(r[k] + j + kPrefetchAhead), _MM_HINT_T0);
      const __m256 ac = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(r[0] + j)), _mm_loadu_ps(r[2] + j), 1);
      const __m256 bd = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(r[1] + j)), _mm_loadu_ps(r[3] + j), 1);
      const __m512d lo = _mm512_maskz_cvtps_pd(0xff, _mm256_shuffle_ps(ac, bd, _MM_SHUFFLE(1, 0, 1, 0)));
      const __m512d hi = _mm512_maskz_cvtps_pd(0xff, _mm256_shuffle_ps(ac, bd, _MM_SHUFFLE(3, 2, 3, 2)));
      acc[q][0] = _mm512_add_pd(acc[q][0], _mm512_mul_pd(lo, v0));
      acc[q][1] = _mm512_add_pd(acc[q][1], _mm512_mul_pd(lo, v1));
      acc[q][2] = _mm512_add_pd(acc[q][2], _mm512_mul_pd(lo, v2));
      acc[q][0] = _mm512_add_pd(acc[q][0], _mm512_mul_pd(hi, w0));
      acc[q][1] = _mm512_add_pd(acc[q][1], _mm512_mul_pd(hi, w1));
      acc[q][2] = _mm512_add_pd(acc[q][2], _mm512_mul_pd(hi, w2));
    }
  }
  if (j + 1 < n) {
    const __m512d v0 = broadcastPair(b0 + j), v1 = broadcastPair(b1 + j), v2 = broadcastPair(b2 + j);
    for (int q = 0; q < Quads; ++q) {
      const __m512d f = quadAt(rows + 4 * q, j);
      acc[q][0] = _mm512_add_pd(acc[q][0], _mm512_mul_pd(f, v0));
      acc[q][1] = _mm512_add_pd(acc[q][1], _mm512_mul_pd(f, v1));
      acc[q][2] = _mm512_add_pd(acc[q][2], _mm512_mul_pd(f, v2));
    }
    j += 2;
  }
  for (int q = 0; q < Quads; ++q) {
    alignas(64) double sum[3][8];
    for (int c = 0; c < 3; ++c) _mm512_store_pd(sum[c], acc[q][c]);
    for (int r = 0; r < 4; ++r) {
      double* lanes[3] = {sum[0] + 2 * r, sum[1] + 2 * r, sum[2] + 2 * r};
      if (j < n) {
        const double fij = rows[4 * q + r][j];
        for (int c = 0; c < 3; ++c) lanes[c][0] += fij * in.b[c][j];
      }
      out[4 * q + r] = DVec3(lanes[0][0] + lanes[0][1], lanes[1][0] + lanes[1][1], lanes[2][0] + lanes[2][1]);
    }
  }
}

constexpr int kRowsPerPass = 8;

}  // namespace

void gatherRowsAvx512(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out) {
  std::size_t i = begin;
  const float* rows[kRowsPerPass];
  for (; i + kRowsPerPass <= end; i += kRowsPerPass) {
    for (int r = 0; r < kRowsPerPass; ++r) rows[r] = in.f + (i + r) * in.n;
    gatherPass<kRowsPerPass / 4>(rows, in, out + (i - begin));
  }
  for (; i + 4 <= end; i += 4) {
    for (int r = 0; r < 4; ++r) rows[r] = in.f + (i + r) * in.n;
    gatherPass<1>(rows, in, out + (i - begin));
  }
  // Fewer than four rows left: the AVX2 kernel (which AVX-512F implies) ends them.
  gatherRowsAvx2(in, i, end, out + (i - begin));
}

#undef PENUMBRA_AVX512

#else

void gatherRowsAvx512(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out) {
  gatherRowsScalar(in, begin, end, out);
}

#endif

}  // namespace penumbra::detail
