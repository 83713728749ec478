#include "raytrace/embree_csg.h"

#include <embree3/rtcore.h>

#include "csg/csg_intersect.h"
#include "raytrace/embree_scene.h"
#include "raytrace/float_error.h"

namespace penumbra {

namespace {

void csgBoundsCallback(const RTCBoundsFunctionArguments* args) {
  const auto* csg = static_cast<const EmbreeCsg*>(args->geometryUserPtr);
  const Bounds3& b = csg->worldBounds[args->primID];
  RTCBounds* out = args->bounds_o;
  out->lower_x = b.lower.x;
  out->lower_y = b.lower.y;
  out->lower_z = b.lower.z;
  out->upper_x = b.upper.x;
  out->upper_y = b.upper.y;
  out->upper_z = b.upper.z;
}

Ray laneRay(RTCRayN* rays, unsigned n, unsigned lane) {
  return {Vec3(RTCRayN_org_x(rays, n, lane), RTCRayN_org_y(rays, n, lane), RTCRayN_org_z(rays, n, lane)),
          RTCRayN_tnear(rays, n, lane),
          Vec3(RTCRayN_dir_x(rays, n, lane), RTCRayN_dir_y(rays, n, lane), RTCRayN_dir_z(rays, n, lane)),
          RTCRayN_tfar(rays, n, lane)};
}

void csgIntersectCallback(const RTCIntersectFunctionNArguments* args) {
  const auto* csg = static_cast<const EmbreeCsg*>(args->geometryUserPtr);
  const CsgSolid& solid = csg->solids[args->primID];
  const unsigned n = args->N;
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned lane = 0; lane < n; ++lane) {
    if (args->valid[lane] != -1) continue;
    const Ray ray = laneRay(rays, n, lane);
    CsgHit hit;
    if (!intersectCsg(solid, ray, hit)) continue;
    const Vec3 ng = csgNormal(solid, csgSurface(solid, ray, hit));
    RTCRayN_tfar(rays, n, lane) = hit.t;
    RTCHitN_Ng_x(hits, n, lane) = ng.x;
    RTCHitN_Ng_y(hits, n, lane) = ng.y;
    RTCHitN_Ng_z(hits, n, lane) = ng.z;
    RTCHitN_u(hits, n, lane) = float(hit.leaf);
    RTCHitN_v(hits, n, lane) = hit.flipped ? 1.0f : 0.0f;
    RTCHitN_primID(hits, n, lane) = args->primID;
    RTCHitN_geomID(hits, n, lane) = args->geomID;
    RTCHitN_instID(hits, n, lane, 0) = args->context->instID[0];
  }
}

void csgOccludedCallback(const RTCOccludedFunctionNArguments* args) {
  const auto* csg = static_cast<const EmbreeCsg*>(args->geometryUserPtr);
  const CsgSolid& solid = csg->solids[args->primID];
  const unsigned n = args->N;
  for (unsigned lane = 0; lane < n; ++lane) {
    if (args->valid[lane] != -1) continue;
    CsgHit hit;
    if (intersectCsg(solid, laneRay(args->ray, n, lane), hit)) RTCRayN_tfar(args->ray, n, lane) = -kInfinity;
  }
}

}  // namespace

std::size_t EmbreeCsg::bytes() const {
  std::size_t total = solids.capacity() * sizeof(CsgSolid) + worldBounds.capacity() * sizeof(Bounds3);
  for (const CsgSolid& s : solids)
    total += s.leaves.capacity() * sizeof(CsgLeaf) + s.program.capacity() * sizeof(CsgInstruction);
  return total;
}

Result<std::unique_ptr<EmbreeCsg>> makeEmbreeCsg(const Scene& scene, const Bounds3& unboundedStandIn) {
  auto csg = std::make_unique<EmbreeCsg>();
  csg->solids.reserve(scene.csgs.size());
  csg->worldBounds.reserve(scene.csgs.size());
  for (const CsgTree& tree : scene.csgs) {
    Result<CsgSolid> solid = compileCsg(tree);
    if (!solid) return solid.error();  // the message names the tree
    for (const CsgLeaf& leaf : solid->leaves)
      if (leaf.material >= scene.materials.size())
        return Error{"CSG object \"" + tree.name + "\" names material " + std::to_string(leaf.material) + " of " +
                     std::to_string(scene.materials.size())};
    Bounds3 box = solid->bounds;
    if (!isFinite(box.lower) || !isFinite(box.upper)) box = box.intersect(unboundedStandIn);
    // An empty solid (an intersection of disjoint parts) still needs a valid
    // box; a point is one, and no ray ever hits the solid anyway.
    if (box.empty()) box = Bounds3(unboundedStandIn.center(), unboundedStandIn.center());
    csg->worldBounds.push_back(box);
    csg->solids.push_back(std::move(solid).value());
  }
  return csg;
}

void attachEmbreeCsg(RTCDevice device, RTCScene scene, unsigned geometryId, const EmbreeCsg& csg) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geometry, unsigned(csg.solids.size()));
  auto* user = const_cast<EmbreeCsg*>(&csg);  // Embree's API is not const-correct; the callbacks only read
  rtcSetGeometryUserData(geometry, user);
  rtcSetGeometryBoundsFunction(geometry, &csgBoundsCallback, user);
  rtcSetGeometryIntersectFunction(geometry, &csgIntersectCallback);
  rtcSetGeometryOccludedFunction(geometry, &csgOccludedCallback);
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, geometryId);
  rtcReleaseGeometry(geometry);
}

CsgShading csgShading(const EmbreeCsg& csg, const Ray& ray, std::uint32_t tree, float t, float u, float v) {
  const CsgSolid& solid = csg.solids[tree];
  const CsgHit hit{t, std::uint16_t(u), v > 0.5f};
  const CsgSurface s = csgSurface(solid, ray, hit);
  const CsgLeaf& leaf = solid.leaves[hit.leaf];
  CsgShading out;
  if (leaf.identity) {
    out.p = s.local.p;
    out.pError = s.local.pError;
  } else {
    out.p = transformPointWithError(leaf.worldFromLeaf, s.local.p, s.local.pError, out.pError);
  }
  out.ng = csgNormal(solid, s);
  out.uv = s.local.uv;
  out.material = s.material;
  return out;
}

Status EmbreeScene::addCsgs() {
  const Scene& scene = *scene_;
  if (scene.csgs.empty()) return {};
  // Trees left unbounded by a half-space get the stand-in addShapes() gives
  // planes: a cube 1e5 times the size of the rest of the scene.
  Bounds3 rest = scene.bounds();
  if (isFinite(scene.camera.eye)) rest.extend(scene.camera.eye);
  if (rest.empty()) rest = Bounds3(Vec3(-1.0f), Vec3(1.0f));
  const float extent = std::max(maxComponent(rest.diagonal()), 1.0f);
  const Bounds3 standIn(rest.center() - Vec3(1e5f * extent), rest.center() + Vec3(1e5f * extent));

  Result<std::unique_ptr<EmbreeCsg>> csg = makeEmbreeCsg(scene, standIn);
  if (!csg) return csg.error();
  csgs_ = std::move(csg).value();
  csgGeometry_ = std::uint32_t(topGeometries_.size());
  attachEmbreeCsg(device_, top_, csgGeometry_, *csgs_);
  topGeometries_.push_back({SurfaceKind::Csg, 0});
  return checkDevice("adding the CSG trees");
}

SurfaceHit EmbreeScene::csgSurface(const Ray& ray, const RayHit& hit) const {
  const CsgShading c = csgShading(*csgs_, ray, hit.primId, hit.t, hit.u, hit.v);
  SurfaceHit s;
  s.p = c.p;
  s.pError = c.pError;
  s.ng = c.ng;
  s.ns = c.ng;
  s.uv = c.uv;
  s.t = hit.t;
  s.material = c.material;
  s.frontFace = glm::dot(ray.direction, s.ng) < 0.0f;
  s.kind = SurfaceKind::Csg;
  s.object = hit.primId;
  s.primitive = 0;
  return s;
}

}  // namespace penumbra
