#pragma once
// Warps of uniform samples in [0,1)^2 onto the domains rendering integrates
// over, each with its density, plus MIS weights and a discrete distribution
// that device code can sample. Local frames are z-up: build one around a
// normal with orthonormalBasis() (engine/math.h).
#include <cstdint>
#include <vector>

#if defined(__SSE2__) && !defined(__CUDA_ARCH__)
#include <xmmintrin.h>
#endif

#include "engine/math.h"

namespace penumbra {

/// A jittered sample of stratum `index` among `count`: the largest square
/// grid m x m <= count is stratified, the count - m^2 samples left over are
/// uniform over the whole square, so any count stays unbiased. `jitter` is
/// uniform in [0,1)^2.
PN_HOST_DEVICE inline Vec2 stratifiedSample2D(std::uint32_t index, std::uint32_t count, Vec2 jitter) {
  auto side = static_cast<std::uint32_t>(std::sqrt(static_cast<float>(count)));
  while (side * side > count) --side;  // the float square root may round up
  while ((side + 1) * (side + 1) <= count) ++side;
  if (index >= side * side) return jitter;
  const float cell = 1.0f / static_cast<float>(side);
  const Vec2 corner(static_cast<float>(index % side), static_cast<float>(index / side));
  // min keeps the far edge out: (side-1 + 0.99999994) / side may round to 1.
  return glm::min((corner + jitter) * cell, Vec2(0x1.fffffep-1f));
}

/// Shirley and Chiu's concentric map: uniform on the unit disk, and strata of
/// the square stay compact on the disk.
PN_HOST_DEVICE inline Vec2 sampleUniformDiskConcentric(Vec2 u) {
  const Vec2 offset = 2.0f * u - Vec2(1.0f);
  if (offset.x == 0.0f && offset.y == 0.0f) return Vec2(0.0f);
  float r, theta;
  if (std::fabs(offset.x) > std::fabs(offset.y)) {
    r = offset.x;
    theta = (kPi / 4.0f) * (offset.y / offset.x);
  } else {
    r = offset.y;
    theta = kPi / 2.0f - (kPi / 4.0f) * (offset.x / offset.y);
  }
  return r * Vec2(std::cos(theta), std::sin(theta));
}

/// Malley's method: the disk lifted to the hemisphere, density cos(theta)/pi.
PN_HOST_DEVICE inline Vec3 sampleCosineHemisphere(Vec2 u) {
  const Vec2 d = sampleUniformDiskConcentric(u);
  const float z = std::sqrt(glm::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return Vec3(d.x, d.y, z);
}

PN_HOST_DEVICE inline float cosineHemispherePdf(float cosTheta) { return glm::max(cosTheta, 0.0f) * kInvPi; }

PN_HOST_DEVICE inline Vec3 sampleUniformSphere(Vec2 u) {
  const float z = 1.0f - 2.0f * u.x;
  const float r = std::sqrt(glm::max(0.0f, 1.0f - z * z));
  const float phi = 2.0f * kPi * u.y;
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

PN_HOST_DEVICE inline float uniformSpherePdf() { return 1.0f / (4.0f * kPi); }

/// Uniform over the directions within the cone around +z of half-angle
/// acos(cosThetaMax) (a sphere light seen from outside, say).
PN_HOST_DEVICE inline Vec3 sampleUniformCone(Vec2 u, float cosThetaMax) {
  const float cosTheta = (1.0f - u.x) + u.x * cosThetaMax;
  const float sinTheta = std::sqrt(glm::max(0.0f, 1.0f - cosTheta * cosTheta));
  const float phi = 2.0f * kPi * u.y;
  return Vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
}

PN_HOST_DEVICE inline float uniformConePdf(float cosThetaMax) { return 1.0f / (2.0f * kPi * (1.0f - cosThetaMax)); }

/// Barycentrics (b0, b1, b2) uniform over a triangle, by Heitz's
/// low-distortion map ("A Low-Distortion Map Between Triangle and Square",
/// 2019): it keeps strata compact where the sqrt map would shear them.
/// On the CPU the two cases are selects, not a branch: which of u.x, u.y is
/// smaller is a coin toss per sample, and the mispredictions showed in the
/// Whitted tracer's profile. The same operations on the same values (halving
/// is exact either way), so the same bits as the branch the GPU runs. Written
/// with SSE because compilers turn plain selects back into the branch.
PN_HOST_DEVICE inline Vec3 sampleUniformTriangleBranching(Vec2 u) {
  float b0, b1;
  if (u.x < u.y) {
    b0 = u.x / 2.0f;
    b1 = u.y - b0;
  } else {
    b1 = u.y / 2.0f;
    b0 = u.x - b1;
  }
  return Vec3(b0, b1, 1.0f - b0 - b1);
}

/// sampleUniformTriangleBranching's bits; on the CPU by selects.
PN_HOST_DEVICE inline Vec3 sampleUniformTriangle(Vec2 u) {
#if defined(__SSE2__) && !defined(__CUDA_ARCH__)
  const __m128 x = _mm_set_ss(u.x), y = _mm_set_ss(u.y);
  const __m128 xSmaller = _mm_cmplt_ss(x, y);
  const __m128 half = _mm_mul_ss(_mm_min_ss(x, y), _mm_set_ss(0.5f));
  const __m128 b0 = _mm_or_ps(_mm_and_ps(xSmaller, half), _mm_andnot_ps(xSmaller, _mm_sub_ss(x, half)));
  const __m128 b1 = _mm_or_ps(_mm_and_ps(xSmaller, _mm_sub_ss(y, half)), _mm_andnot_ps(xSmaller, half));
  const float f0 = _mm_cvtss_f32(b0), f1 = _mm_cvtss_f32(b1);
  return Vec3(f0, f1, 1.0f - f0 - f1);
#else
  return sampleUniformTriangleBranching(u);
#endif
}

/// Veach's power heuristic (beta = 2): the MIS weight of a sample drawn
/// nf times from pdf f where g would have drawn it ng times.
PN_HOST_DEVICE inline float powerHeuristic(int nf, float fPdf, int ng, float gPdf) {
  const float f = static_cast<float>(nf) * fPdf;
  const float g = static_cast<float>(ng) * gPdf;
  if (std::isinf(f * f)) return 1.0f;  // also catches a delta distribution
  if (f == 0.0f && g == 0.0f) return 0.0f;
  return (f * f) / (f * f + g * g);
}

/// A discrete distribution over n items, sampled by binary search of its
/// cumulative table; read-only, so device code can share one table.
/// cdf holds n + 1 entries: cdf[0] = 0, cdf[n] = 1, item i owns [cdf[i], cdf[i+1]).
/// total is the sum of the weights, kept for callers that need the
/// unnormalised value (for example the total power of the lights).
struct Distribution1DView {  // 16 bytes
  const float* cdf;
  int n;
  float total;

  /// The item that u in [0,1) falls on; pdf is its probability (a mass, not
  /// a density). Items of weight zero are never chosen.
  PN_HOST_DEVICE int sample(float u, float& pdf) const { return sampleWithin(u, 0, n, pdf); }

  /// sample() with the search started from [lo, hi), which must hold u's
  /// item (cdf[lo] <= u < cdf[hi] for the clamped u): a guide table's
  /// narrowing (raytrace/filter.cpp) gives the same answer in fewer steps.
  PN_HOST_DEVICE int sampleWithin(float u, int lo, int hi, float& pdf) const {
    u = glm::clamp(u, 0.0f, 0x1.fffffep-1f);
    while (hi - lo > 1) {
      const int mid = lo + (hi - lo) / 2;
      if (cdf[mid] <= u) lo = mid;
      else hi = mid;
    }
    pdf = cdf[lo + 1] - cdf[lo];
    return lo;
  }

  PN_HOST_DEVICE float probability(int i) const { return cdf[i + 1] - cdf[i]; }
};

/// The normalised cumulative table of `weights` (n + 1 entries, summed in
/// double). Negative or NaN weights count as zero; when all weights are zero
/// the table is uniform so that sampling still returns a valid index.
std::vector<float> buildCdf(const std::vector<float>& weights);

/// The sum of the weights as buildCdf counts them, for Distribution1DView::total.
float cdfTotal(const std::vector<float>& weights);

}  // namespace penumbra
