#pragma once
// Which radiosity element a ray-traced hit lies on, for the integrators that
// show a radiosity solution through rays. A hit names its Scene surface (a
// polygon, or a triangle of a mesh instance); that surface is one patch, and
// a 2D grid over the patch's plane narrows the elements to test to the few
// whose bounding boxes overlap the hit's cell. Works for any element layout,
// so adaptively refined meshes need nothing special. A hit on an analytic
// shape or a CSG solid lies on the curved surface, off its facets' planes:
// its element is the nearest one among that solid's (radiosity/nearest_element.h).
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "radiosity/mesher.h"
#include "radiosity/nearest_element.h"
#include "raytrace/embree_scene.h"

namespace penumbra {

class ElementLocator {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  explicit ElementLocator(const RadiosityMesh& mesh);

  /// The patch of a hit (for a solid, the facet nearest the hit point); kNone
  /// for surfaces radiosity did not mesh (planes, solids that failed to mesh).
  std::uint32_t patchOf(const SurfaceHit& hit) const;
  /// The element of `patch` whose polygon holds p (projected onto the patch's
  /// plane); the least outside one when rounding puts p just outside them all.
  std::uint32_t elementAt(std::uint32_t patch, const DVec3& p) const;
  /// Both in one; kNone when the hit is on no patch.
  std::uint32_t elementAt(const SurfaceHit& hit) const;

 private:
  struct PatchGrid {
    DVec3 origin, u, w;     // the patch plane's frame
    double x0 = 0.0, y0 = 0.0;  // the lower corner of the grid, in (u, w)
    double cellX = 1.0, cellY = 1.0;
    std::uint32_t nx = 1, ny = 1;
    std::uint32_t firstCell = 0;  // into cellStart_
  };
  /// How far p is inside the element's polygon (negative outside), in the plane's units.
  double insideDistance(const PatchGrid& grid, std::uint32_t element, double x, double y) const;
  /// The element of a Shape or Csg hit: the nearest facet element of that solid.
  std::uint32_t solidElementAt(const SurfaceHit& hit) const;

  const RadiosityMesh* mesh_;
  std::vector<std::uint32_t> polygonPatch_;                   // per Scene::polygons entry
  std::unordered_map<std::uint64_t, std::uint32_t> meshPatch_;  // (instance, triangle) -> patch
  std::unordered_map<std::uint64_t, std::uint32_t> solidIndex_;  // (Shape or Csg, object) -> into solids_
  std::vector<NearestElementIndex> solids_;
  std::vector<PatchGrid> grids_;                              // per patch
  std::vector<std::uint32_t> cellStart_;                      // per cell, into cellElements_; one past the end
  std::vector<std::uint32_t> cellElements_;
};

}  // namespace penumbra
