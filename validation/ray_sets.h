#pragma once
// The ray batches the GPU traversal is validated and timed on. Secondary rays
// start where reference (Embree) hits landed, so that the GPU and Embree
// trace exactly the same rays. Plain C++.
#include <cstdint>
#include <vector>

#include "cuda/bvh_build.h"
#include "engine/camera.h"
#include "engine/ray.h"

namespace penumbra::cuda {

inline constexpr std::uint32_t kNoReferenceHit = 0xFFFFFFFFu;

/// A hit as any tracer reports it, in TriangleSoup numbering; kNoHit on a miss.
struct ReferenceHit {
  float t;
  std::uint32_t triangle;
};

/// One pinhole ray per pixel of a width x height image from `camera`, in scanline order.
std::vector<Ray> primaryRays(const Camera& camera, int width, int height);

/// The same rays in tiles of tileWidth x tileHeight pixels (tiles in scanline
/// order, pixels within a tile too; edge tiles clipped): 8 x 4 gives each warp
/// of 32 lanes a square-ish patch of the image instead of a 32-pixel strip,
/// as a GPU renderer launching 2D thread blocks does.
std::vector<Ray> tiledPrimaryRays(const Camera& camera, int width, int height, int tileWidth = 8, int tileHeight = 4);

/// From each hit of `rays` (offset off the surface), towards a random point
/// of `target`; tMax stops just short of it. Missed rays give no shadow ray.
std::vector<Ray> shadowRays(const TriangleSoup& soup, const std::vector<Ray>& rays,
                            const std::vector<ReferenceHit>& hits, const Bounds3& target, std::uint64_t seed);

/// From each hit, a cosine-distributed direction about the geometric normal on
/// the side the ray came from: incoherent rays, as a diffuse bounce makes.
std::vector<Ray> diffuseRays(const TriangleSoup& soup, const std::vector<Ray>& rays,
                             const std::vector<ReferenceHit>& hits, std::uint64_t seed);

/// The hard cases, `count` rays of one kind:
enum class HardRayKind : std::uint8_t {
  StartOnSurface,  // from a random point of a triangle, offset as the renderer does, in a random direction
  Grazing,         // 0.06 to 0.6 degrees off a triangle's plane, through its centroid
  AtEdgeOrVertex,  // from outside the scene at a random point of an edge, or at a vertex
  AlongEdge,       // in a triangle's plane along its edge: t is not defined on that triangle
};
std::vector<Ray> hardRays(const TriangleSoup& soup, HardRayKind kind, std::size_t count, std::uint64_t seed);

/// Where a ray leaving the hit point of `ray` should start (pbrt-style offset).
Vec3 spawnOrigin(const TriangleSoup& soup, const Ray& ray, const ReferenceHit& hit, Vec3& normalTowardsRay);

}  // namespace penumbra::cuda
