#pragma once
// The arbiter for rays on which two tracers disagree: every triangle of the
// soup tested in double precision (Moller-Trumbore, 2^-53 rounding against the
// tracers' 2^-24), sharing no code with Embree or with our traversal. It is
// brute force, O(triangles) per ray: meant for the few rays in a batch that
// the tracers answer differently, not for whole batches.
#include <cstdint>
#include <vector>

#include "engine/math.h"
#include "engine/ray.h"

namespace penumbra::cuda {

/// What exact arithmetic allows a float tracer to answer for one ray, from
/// one pass over the triangles. A hit is certain when it lies inside its
/// triangle and the ray's interval by more than float rounding can move it,
/// possible when it lies inside both to within that rounding.
class ExactAnswers {
 public:
  static constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;

  ExactAnswers(const std::vector<Vec3>& vertices, const Ray& ray);

  /// A closest hit naming `triangle` at distance t, or a miss (kNoTriangle):
  /// a possible hit not behind a certain one (unless at one distance with it),
  /// or a miss where no hit is certain.
  bool allowsClosest(std::uint32_t triangle, double t) const;
  /// An any-hit answer: occluded where some hit is possible, clear where none is certain.
  bool allowsOcclusion(bool occluded) const { return occluded ? !possible_.empty() : !anyCertain_; }

 private:
  std::vector<std::uint32_t> possible_;  // triangles a tracer may report
  bool anyCertain_ = false;
  double closestCertain_;                // distance of the nearest certain hit; +inf without one
  double closestCertainSlack_ = 0.0;     // how far rounding can move it
};

}  // namespace penumbra::cuda
