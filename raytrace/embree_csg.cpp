#include "raytrace/embree_csg.h"

#include "csg/csg_intersect.h"
#include "engine/float_error.h"
#include "raytrace/embree_scene.h"
#include "raytrace/embree_user_geometry.h"

namespace penumbra {

bool EmbreeCsg::intersect(unsigned tree, const Ray& ray, UserGeometryHit& out) const {
  const CsgSolid& solid = solids[tree];
  CsgHit hit;
  if (!intersectCsg(solid, ray, hit)) return false;
  out.t = hit.t;
  out.ng = csgNormal(solid, csgSurface(solid, ray, hit));
  out.u = float(hit.leaf);
  out.v = hit.flipped ? 1.0f : 0.0f;
  return true;
}

bool EmbreeCsg::occluded(unsigned tree, const Ray& ray) const {
  CsgHit hit;
  return intersectCsg(solids[tree], ray, hit);
}

std::size_t EmbreeCsg::bytes() const {
  std::size_t total = solids.capacity() * sizeof(CsgSolid) + worldBounds.capacity() * sizeof(Bounds3);
  for (const CsgSolid& s : solids) {
    total += s.leaves.capacity() * sizeof(CsgLeaf) + s.program.capacity() * sizeof(CsgInstruction) +
             s.meshes.capacity() * sizeof(CsgMeshLeaf);
    for (const CsgMeshLeaf& m : s.meshes) total += m.bytes();
  }
  return total;
}

Result<std::unique_ptr<EmbreeCsg>> makeEmbreeCsg(const Scene& scene, const Bounds3& unboundedStandIn) {
  auto csg = std::make_unique<EmbreeCsg>();
  csg->solids.reserve(scene.csgs.size());
  csg->worldBounds.reserve(scene.csgs.size());
  for (const CsgTree& tree : scene.csgs) {
    Result<CsgSolid> solid = compileCsg(tree);
    if (!solid) return solid.error();  // the message names the tree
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
  attachUserGeometry(device, scene, geometryId, csg);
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
  // Trees left unbounded by a half-space get the stand-in addShapes() gives planes.
  Result<std::unique_ptr<EmbreeCsg>> csg = makeEmbreeCsg(scene, unboundedStandIn(scene));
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
