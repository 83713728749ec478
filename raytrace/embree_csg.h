#pragma once
// The scene's CSG trees as one Embree user geometry: primitive i is
// Scene::csgs[i], compiled once (csg/csg_solid.h) and cast exactly per ray
// (csg/csg_intersect.h). Each primitive's box follows its operations, so an
// intersection or a difference is culled by the part that can hold anything.
//
// A hit's leaf and side travel in Embree's u and v (small integers are exact
// in float), so the shading record needs no second cast of the tree.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "csg/csg_solid.h"
#include "engine/scene.h"
#include "engine/status.h"

typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;

namespace penumbra {

struct UserGeometryHit;

/// A user geometry in the sense of embree_user_geometry.h.
struct EmbreeCsg {
  std::vector<CsgSolid> solids;      // parallel to Scene::csgs
  std::vector<Bounds3> worldBounds;  // finite stand-ins where a tree is unbounded

  std::size_t bytes() const;

  unsigned primitiveCount() const { return unsigned(solids.size()); }
  Bounds3 primitiveBounds(unsigned tree) const { return worldBounds[tree]; }
  /// The hit's leaf and side go in u and v (see above).
  bool intersect(unsigned tree, const Ray& ray, UserGeometryHit& hit) const;
  bool occluded(unsigned tree, const Ray& ray) const;
};

/// Compiles every tree; fails naming the first that can not be evaluated.
/// Unbounded trees (a half-space in a union) get `unboundedStandIn` as their box.
Result<std::unique_ptr<EmbreeCsg>> makeEmbreeCsg(const Scene& scene, const Bounds3& unboundedStandIn);

/// Attaches the trees to `scene` as one user geometry under `geometryId`.
/// `csg` must outlive the Embree scene; the geometry is committed here.
void attachEmbreeCsg(RTCDevice device, RTCScene scene, unsigned geometryId, const EmbreeCsg& csg);

/// What the shading record needs of a hit, in world space.
struct CsgShading {
  Vec3 p;
  Vec3 pError;
  Vec3 ng;  // unit, pointing out of the solid
  Vec2 uv;  // the leaf's surface parameters
  MaterialId material;
};

/// Resolves a hit that `ray` made on primitive `tree` (Embree's primID) at
/// parameter t, with Embree's u and v as the intersect callback set them.
CsgShading csgShading(const EmbreeCsg& csg, const Ray& ray, std::uint32_t tree, float t, float u, float v);

}  // namespace penumbra
