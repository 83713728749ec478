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

struct ExactHit {
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  double t = 0.0;
  std::uint32_t triangle = kNone;  // soup numbering; kNone on a miss
  /// How far inside the triangle the hit is: its smallest barycentric. Near 0
  /// the ray passes through an edge or a vertex, where only the rounding of a
  /// float tracer decides which neighbour it names.
  double insideBy = 0.0;
  bool hit() const { return triangle != kNone; }
};

/// The closest hit in (tMin, tMax) over the triangles of `vertices` (three per triangle).
ExactHit exactClosestHit(const std::vector<Vec3>& vertices, const Ray& ray);

/// Every triangle hit in (tMin, tMax), for an any-hit query: the ray is
/// occluded when this is not empty.
std::vector<ExactHit> exactHits(const std::vector<Vec3>& vertices, const Ray& ray);

/// Whether a float tracer's hit at distance t (or a miss, triangle kNone) is
/// one exact arithmetic could give to within float rounding: the same
/// triangle, or one the ray passes at the same distance, or, for a hit the
/// exact test puts within rounding of the ray's ends or of an edge, either answer.
bool exactlyPlausible(const std::vector<Vec3>& vertices, const Ray& ray, std::uint32_t triangle, double t);

/// The same for an any-hit answer.
bool exactlyPlausibleOcclusion(const std::vector<Vec3>& vertices, const Ray& ray, bool occluded);

}  // namespace penumbra::cuda
