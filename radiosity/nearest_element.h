#pragma once
// The element nearest a point, among the elements of one tessellated solid.
// A ray hit on an analytic shape or a CSG solid lies on the true curved
// surface, not on the facets that stand for it in the radiosity mesh, so no
// facet's plane holds it; the facet it belongs to is the one nearest to it
// (facets lie within the tessellation tolerance of the surface). A uniform 3D
// grid over the solid's elements keeps the search to the few cells around
// the point: rings of cells are searched outwards until no unsearched cell
// can hold anything nearer than the best element found.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "radiosity/mesher.h"

namespace penumbra {

/// Distance from p to the element's convex polygon (0 inside it, in its plane).
double distanceToElement(const RadiosityMesh& mesh, std::uint32_t element, const DVec3& p);

class NearestElementIndex {
 public:
  /// Indexes `elements` of `mesh` (which must outlive the index).
  NearestElementIndex(const RadiosityMesh& mesh, std::span<const std::uint32_t> elements);

  /// The indexed element nearest p; ties go to the lowest id. kNone when nothing is indexed.
  std::uint32_t nearest(const DVec3& p) const;

  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

 private:
  std::array<int, 3> cellOf(const DVec3& p) const;

  const RadiosityMesh* mesh_;
  DVec3 origin_{0.0};
  DVec3 cell_{1.0};
  double smallestCell_ = 1.0;
  std::array<int, 3> counts_{1, 1, 1};
  std::vector<std::uint32_t> cellStart_;  // per cell, into cellElements_; one past the end
  std::vector<std::uint32_t> cellElements_;
};

}  // namespace penumbra
