// The scalar and SSE2 gather kernels and the choice between all of them.
// SSE2 is in every x86-64 build; AVX2 and AVX-512 (gather_avx2.cpp,
// gather_avx512.cpp) are compiled for their targets function by function and
// run only where the CPU reports them, since the build has no -march.
#include "radiosity/gather_kernels.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace penumbra::detail {

namespace {

/// The definition every kernel reproduces: even j into s, odd j into t.
DVec3 gatherRow(const float* row, const GatherInput& in) {
  const double *b0 = in.b[0], *b1 = in.b[1], *b2 = in.b[2];
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, t0 = 0.0, t1 = 0.0, t2 = 0.0;
  std::size_t j = 0;
  for (; j + 1 < in.n; j += 2) {
    const double f0 = row[j], f1 = row[j + 1];
    s0 += f0 * b0[j];
    s1 += f0 * b1[j];
    s2 += f0 * b2[j];
    t0 += f1 * b0[j + 1];
    t1 += f1 * b1[j + 1];
    t2 += f1 * b2[j + 1];
  }
  if (j < in.n) {
    const double fij = row[j];
    s0 += fij * b0[j];
    s1 += fij * b1[j];
    s2 += fij * b2[j];
  }
  return DVec3(s0 + t0, s1 + t1, s2 + t2);
}

#if defined(__SSE2__)
/// Two rows at once, each with exactly gatherRow's operations and order
/// (lane 0 of a sum is gatherRow's s, lane 1 its t).
void gatherRowPair(const float* rowA, const float* rowB, const GatherInput& in, DVec3& outA, DVec3& outB) {
  const double *b0 = in.b[0], *b1 = in.b[1], *b2 = in.b[2];
  const std::size_t n = in.n;
  __m128d a0 = _mm_setzero_pd(), a1 = a0, a2 = a0, c0 = a0, c1 = a0, c2 = a0;
  std::size_t j = 0;
  for (; j + 1 < n; j += 2) {
    if (j % 16 == 0 && j + kPrefetchAhead < n) {
      _mm_prefetch(reinterpret_cast<const char*>(rowA + j + kPrefetchAhead), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(rowB + j + kPrefetchAhead), _MM_HINT_T0);
    }
    const __m128d fa = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadu_si64(rowA + j)));
    const __m128d fb = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadu_si64(rowB + j)));
    const __m128d v0 = _mm_loadu_pd(b0 + j), v1 = _mm_loadu_pd(b1 + j), v2 = _mm_loadu_pd(b2 + j);
    a0 = _mm_add_pd(a0, _mm_mul_pd(fa, v0));
    a1 = _mm_add_pd(a1, _mm_mul_pd(fa, v1));
    a2 = _mm_add_pd(a2, _mm_mul_pd(fa, v2));
    c0 = _mm_add_pd(c0, _mm_mul_pd(fb, v0));
    c1 = _mm_add_pd(c1, _mm_mul_pd(fb, v1));
    c2 = _mm_add_pd(c2, _mm_mul_pd(fb, v2));
  }
  alignas(16) double a[6], c[6];
  _mm_store_pd(a, a0), _mm_store_pd(a + 2, a1), _mm_store_pd(a + 4, a2);
  _mm_store_pd(c, c0), _mm_store_pd(c + 2, c1), _mm_store_pd(c + 4, c2);
  if (j < n) {
    const double fa = rowA[j], fb = rowB[j];
    a[0] += fa * b0[j], a[2] += fa * b1[j], a[4] += fa * b2[j];
    c[0] += fb * b0[j], c[2] += fb * b1[j], c[4] += fb * b2[j];
  }
  outA = DVec3(a[0] + a[1], a[2] + a[3], a[4] + a[5]);
  outB = DVec3(c[0] + c[1], c[2] + c[3], c[4] + c[5]);
}
#endif

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define PENUMBRA_GATHER_CPU_CHECK 1
bool cpuHas(GatherPath path) {
  __builtin_cpu_init();
  return path == GatherPath::avx512 ? __builtin_cpu_supports("avx512f") : __builtin_cpu_supports("avx2");
}
#endif

}  // namespace

std::string_view gatherPathName(GatherPath path) {
  switch (path) {
    case GatherPath::scalar: return "scalar";
    case GatherPath::sse2: return "sse2";
    case GatherPath::avx2: return "avx2";
    case GatherPath::avx512: return "avx512";
  }
  return "?";
}

bool gatherPathSupported(GatherPath path) {
  switch (path) {
    case GatherPath::scalar: return true;
#if defined(__SSE2__)
    case GatherPath::sse2: return true;
#endif
#if defined(PENUMBRA_GATHER_CPU_CHECK)
    case GatherPath::avx2:
    case GatherPath::avx512: return cpuHas(path);
#endif
    default: return false;
  }
}

GatherPath fastestGatherPath() {
  static const GatherPath fastest = [] {
    for (GatherPath p : {GatherPath::avx512, GatherPath::avx2, GatherPath::sse2})
      if (gatherPathSupported(p)) return p;
    return GatherPath::scalar;
  }();
  return fastest;
}

void gatherRowsScalar(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out) {
  for (std::size_t i = begin; i < end; ++i) out[i - begin] = gatherRow(in.f + i * in.n, in);
}

void gatherRowsSse2(const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out) {
  std::size_t i = begin;
#if defined(__SSE2__)
  for (; i + 1 < end; i += 2)
    gatherRowPair(in.f + i * in.n, in.f + (i + 1) * in.n, in, out[i - begin], out[i + 1 - begin]);
#endif
  gatherRowsScalar(in, i, end, out + (i - begin));
}

void gatherRows(GatherPath path, const GatherInput& in, std::size_t begin, std::size_t end, DVec3* out) {
  switch (path) {
    case GatherPath::avx512: return gatherRowsAvx512(in, begin, end, out);
    case GatherPath::avx2: return gatherRowsAvx2(in, begin, end, out);
    case GatherPath::sse2: return gatherRowsSse2(in, begin, end, out);
    case GatherPath::scalar: return gatherRowsScalar(in, begin, end, out);
  }
}

}  // namespace penumbra::detail
