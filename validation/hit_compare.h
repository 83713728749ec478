#pragma once
// Ray-by-ray comparison of two tracers' answers on the same rays: the
// acceptance rule of the GPU traversal. Two closest hits agree when
// they name the same triangle; they tie when they name different triangles at
// distances within 1e-5 relative (a shared edge, a vertex, coplanar overlap).
// A hit on one side and a miss on the other is never a tie.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cuda/bvh_traverse.h"
#include "validation/ray_sets.h"

namespace penumbra::cuda {

inline constexpr float kTieRelativeDistance = 1e-5f;

struct HitComparison {
  std::size_t rays = 0;
  std::size_t sameTriangle = 0;  // both miss, or both name the same triangle
  std::size_t ties = 0;          // different triangles, distances within kTieRelativeDistance
  std::size_t mismatches = 0;    // anything else: a hit against a miss, or different distances
  std::size_t firstMismatch = std::size_t(-1);
  /// Mismatches by which side went farther (a miss counts as infinitely far):
  /// where the reference went farther it passed something the candidate hit,
  /// as a non-watertight test leaking through an edge does.
  std::size_t referenceFarther = 0;
  std::size_t candidateFarther = 0;
  double largestSameTriangleDistanceError = 0.0;  // relative, over rays naming the same triangle
  /// After arbitrate*: each mismatch re-decided in double precision
  /// (validation/exact_reference.h). A mismatch where exact arithmetic allows the
  /// candidate's answer and not the reference's is the reference's error;
  /// where it allows both (the ray passes within float rounding of an edge or
  /// an interval end) it is a rounding tie; where it does not allow the
  /// candidate's, the candidate is wrong. Mismatches past the arbitration cap
  /// stay undecided and count against the candidate.
  bool arbitrated = false;
  std::size_t referenceErrors = 0, roundingTies = 0, candidateErrors = 0, undecided = 0;

  double sameFraction() const { return rays ? double(sameTriangle) / double(rays) : 1.0; }
  /// The acceptance rule: >= 99.99% identical and every difference a tie,
  /// or, once arbitrated, a rounding tie or the reference's error.
  bool acceptable() const {
    const std::size_t against = arbitrated ? candidateErrors + undecided : mismatches;
    return against == 0 && sameFraction() >= 0.9999;
  }
  std::string summary() const;
};

HitComparison compareClosestHits(const std::vector<ReferenceHit>& reference, const std::vector<GpuHit>& hits);

/// A GPU tracer's hits as the reference side of a comparison (one kernel or layout against another).
std::vector<ReferenceHit> asReferenceHits(const std::vector<GpuHit>& hits);

/// Occlusion answers; a difference counts as a mismatch (there is no distance to tie on).
HitComparison compareOcclusion(const std::vector<std::uint8_t>& reference, const std::vector<std::uint8_t>& occluded);

/// Re-decides the first `cap` mismatches of `c` (made by the compare above on
/// these rays over the triangles `vertices`, three per triangle) in double
/// precision; brute force, so meant for the few mismatches of a batch.
void arbitrateClosestHits(HitComparison& c, const std::vector<Vec3>& vertices, const std::vector<Ray>& rays,
                          const std::vector<ReferenceHit>& reference, const std::vector<GpuHit>& hits,
                          std::size_t cap = 1000);
void arbitrateOcclusion(HitComparison& c, const std::vector<Vec3>& vertices, const std::vector<Ray>& rays,
                        const std::vector<std::uint8_t>& reference, const std::vector<std::uint8_t>& occluded,
                        std::size_t cap = 1000);

}  // namespace penumbra::cuda
