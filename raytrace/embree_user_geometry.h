#pragma once
// Embree user geometry over any primitive set that answers three questions
// in world space: a primitive's box, a ray's closest hit on it inside
// (tnear, tfar), and whether it blocks a ray there. The callbacks Embree
// calls (bounds, and the per-lane intersect and occluded loops of its ray
// packets) are the same for every such set, so they live here once; the
// analytic shapes (embree_shapes.cpp) and the CSG trees (embree_csg.cpp)
// differ only in what their Geometry type computes.
//
// Geometry must provide:
//   unsigned primitiveCount() const;
//   Bounds3 primitiveBounds(unsigned prim) const;                          // finite
//   bool intersect(unsigned prim, const Ray& ray, UserGeometryHit& hit) const;  // hit.t in (tMin, tMax)
//   bool occluded(unsigned prim, const Ray& ray) const;
#include <embree3/rtcore.h>

#include <algorithm>

#include "engine/bounds.h"
#include "engine/ray.h"
#include "engine/scene.h"

namespace penumbra {

/// What a user geometry hands back to Embree: the ray parameter, the world
/// geometric normal, and two floats of its own (Embree's u and v) that the
/// shading step reads back.
struct UserGeometryHit {
  float t;
  Vec3 ng;
  float u = 0.0f;
  float v = 0.0f;
};

namespace user_geometry_detail {

inline Ray laneRay(RTCRayN* rays, unsigned n, unsigned lane) {
  return {Vec3(RTCRayN_org_x(rays, n, lane), RTCRayN_org_y(rays, n, lane), RTCRayN_org_z(rays, n, lane)),
          RTCRayN_tnear(rays, n, lane),
          Vec3(RTCRayN_dir_x(rays, n, lane), RTCRayN_dir_y(rays, n, lane), RTCRayN_dir_z(rays, n, lane)),
          RTCRayN_tfar(rays, n, lane)};
}

template <class Geometry>
void bounds(const RTCBoundsFunctionArguments* args) {
  const auto* g = static_cast<const Geometry*>(args->geometryUserPtr);
  const Bounds3 b = g->primitiveBounds(args->primID);
  RTCBounds* out = args->bounds_o;
  out->lower_x = b.lower.x;
  out->lower_y = b.lower.y;
  out->lower_z = b.lower.z;
  out->upper_x = b.upper.x;
  out->upper_y = b.upper.y;
  out->upper_z = b.upper.z;
}

template <class Geometry>
void intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* g = static_cast<const Geometry*>(args->geometryUserPtr);
  const unsigned n = args->N;
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned lane = 0; lane < n; ++lane) {
    if (args->valid[lane] != -1) continue;
    UserGeometryHit hit;
    if (!g->intersect(args->primID, laneRay(rays, n, lane), hit)) continue;
    RTCRayN_tfar(rays, n, lane) = hit.t;
    RTCHitN_Ng_x(hits, n, lane) = hit.ng.x;
    RTCHitN_Ng_y(hits, n, lane) = hit.ng.y;
    RTCHitN_Ng_z(hits, n, lane) = hit.ng.z;
    RTCHitN_u(hits, n, lane) = hit.u;
    RTCHitN_v(hits, n, lane) = hit.v;
    RTCHitN_primID(hits, n, lane) = args->primID;
    RTCHitN_geomID(hits, n, lane) = args->geomID;
    RTCHitN_instID(hits, n, lane, 0) = args->context->instID[0];
  }
}

template <class Geometry>
void occluded(const RTCOccludedFunctionNArguments* args) {
  const auto* g = static_cast<const Geometry*>(args->geometryUserPtr);
  const unsigned n = args->N;
  for (unsigned lane = 0; lane < n; ++lane) {
    if (args->valid[lane] != -1) continue;
    if (g->occluded(args->primID, laneRay(args->ray, n, lane))) RTCRayN_tfar(args->ray, n, lane) = -kInfinity;
  }
}

}  // namespace user_geometry_detail

/// The box that stands in for an unbounded primitive (a plane, a CSG tree
/// with a half-space in a union), since Embree's builder needs finite boxes:
/// a cube 1e5 times the size of everything else (camera included) around the
/// scene's centre. A ray from anywhere near the scene that meets the
/// primitive beyond that distance does so at a grazing angle under which its
/// visible strip is far thinner than a pixel, so nothing is lost.
inline Bounds3 unboundedStandIn(const Scene& scene) {
  Bounds3 rest = scene.bounds();
  if (isFinite(scene.camera.eye)) rest.extend(scene.camera.eye);
  if (rest.empty()) rest = Bounds3(Vec3(-1.0f), Vec3(1.0f));
  const float extent = std::max(maxComponent(rest.diagonal()), 1.0f);
  return Bounds3(rest.center() - Vec3(1e5f * extent), rest.center() + Vec3(1e5f * extent));
}

/// Attaches `geometry` to `scene` as one committed user geometry under
/// `geometryId`; `geometry` must outlive the Embree scene.
template <class Geometry>
void attachUserGeometry(RTCDevice device, RTCScene scene, unsigned geometryId, const Geometry& geometry) {
  RTCGeometry handle = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(handle, geometry.primitiveCount());
  auto* user = const_cast<Geometry*>(&geometry);  // Embree's API is not const-correct; the callbacks only read
  rtcSetGeometryUserData(handle, user);
  rtcSetGeometryBoundsFunction(handle, &user_geometry_detail::bounds<Geometry>, user);
  rtcSetGeometryIntersectFunction(handle, &user_geometry_detail::intersect<Geometry>);
  rtcSetGeometryOccludedFunction(handle, &user_geometry_detail::occluded<Geometry>);
  rtcCommitGeometry(handle);
  rtcAttachGeometryByID(scene, handle, geometryId);
  rtcReleaseGeometry(handle);
}

}  // namespace penumbra
