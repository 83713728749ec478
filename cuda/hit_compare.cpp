#include "cuda/hit_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace penumbra::cuda {

std::string HitComparison::summary() const {
  char text[320];
  std::snprintf(text, sizeof(text),
                "%zu rays: %.5f%% identical, %zu ties, %zu mismatches (reference farther %zu, candidate farther %zu), "
                "same-id t err %.2e",
                rays, 100.0 * sameFraction(), ties, mismatches, referenceFarther, candidateFarther,
                largestSameTriangleDistanceError);
  return text;
}

HitComparison compareClosestHits(const std::vector<ReferenceHit>& reference, const std::vector<GpuHit>& hits) {
  HitComparison c;
  c.rays = std::min(reference.size(), hits.size());
  c.mismatches = std::max(reference.size(), hits.size()) - c.rays;
  for (std::size_t i = 0; i < c.rays; ++i) {
    const bool refHit = reference[i].triangle != kNoReferenceHit, gotHit = hits[i].triangle != GpuHit::kNoHit;
    const double scale = std::max(std::fabs(double(reference[i].t)), std::fabs(double(hits[i].t)));
    const double difference = std::fabs(double(reference[i].t) - double(hits[i].t));
    if (!refHit && !gotHit) {
      ++c.sameTriangle;
    } else if (refHit && gotHit && reference[i].triangle == hits[i].triangle) {
      ++c.sameTriangle;
      if (scale > 0.0) c.largestSameTriangleDistanceError = std::max(c.largestSameTriangleDistanceError, difference / scale);
    } else if (refHit && gotHit && difference <= kTieRelativeDistance * scale) {
      ++c.ties;
    } else {
      if (c.mismatches == 0) c.firstMismatch = i;
      ++c.mismatches;
      const float refT = refHit ? reference[i].t : kInfinity, gotT = gotHit ? hits[i].t : kInfinity;
      if (refT > gotT) ++c.referenceFarther;
      else ++c.candidateFarther;
    }
  }
  return c;
}

HitComparison compareOcclusion(const std::vector<std::uint8_t>& reference, const std::vector<std::uint8_t>& occluded) {
  HitComparison c;
  c.rays = std::min(reference.size(), occluded.size());
  c.mismatches = std::max(reference.size(), occluded.size()) - c.rays;
  for (std::size_t i = 0; i < c.rays; ++i) {
    if ((reference[i] != 0) == (occluded[i] != 0)) {
      ++c.sameTriangle;
    } else {
      if (c.mismatches == 0) c.firstMismatch = i;
      ++c.mismatches;
      if (occluded[i] != 0) ++c.referenceFarther;
      else ++c.candidateFarther;
    }
  }
  return c;
}

}  // namespace penumbra::cuda
