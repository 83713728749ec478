#pragma once
// Exact ray casting of a compiled CSG tree (Roth 1982): every leaf gives the
// spans of the ray's line inside it, the postfix program combines the lists
// by the set operations, and the first boundary of the result inside the
// ray's extent is the hit. Spans are never clipped to the extent, so a ray
// that starts inside the solid hits its exit: CSG glass refracts correctly.
// Fixed-size buffers on the stack; nothing is allocated per ray. Mesh leaves
// (mesh_leaf.h) are host code: a tree with one is not for CUDA kernels.
#include "csg/csg_solid.h"
#include "csg/csg_spans.h"
#include "engine/shape_intersect.h"

namespace penumbra {

/// The first boundary crossing of the solid in (tMin, tMax).
struct CsgHit {
  float t;
  std::uint16_t leaf;  // index into CsgSolid::leaves
  bool flipped;        // the surface is the leaf's, seen from its outside (a subtracted solid's)
};

/// A hit resolved on its leaf's surface.
struct CsgSurface {
  SurfacePoint local;  // in the leaf's space; local.normal points out of the whole solid
  std::uint32_t leaf;
  MaterialId material;
};

namespace detail {

PN_HOST_DEVICE inline void csgLeafSpans(const CsgSolid& solid, std::uint16_t id, const Ray& ray, float eps,
                                        CsgSpanList& out) {
  out.count = 0;
  const CsgLeaf& leaf = solid.leaves[id];
  const Ray local = leaf.identity ? ray : leaf.leafFromWorld.ray(ray);
  if (leaf.kind == CsgNodeKind::Mesh) {
    csgMeshSpans(solid.meshes[leaf.mesh], local, eps, id, out);  // an affine map keeps t, and so eps
    return;
  }
  if (leaf.kind == CsgNodeKind::Torus) {
    SolidSpan spans[2];
    const int n = intersectSpans(leaf.torus, local, spans);
    for (int i = 0; i < n; ++i) out.push({{spans[i].enter.t, id, 0, 0}, {spans[i].exit.t, id, 0, 0}});
    return;
  }
  SolidSpan span;
  if (intersectSpan(leaf.shape, local, span)) out.push({{span.enter.t, id, 0, 0}, {span.exit.t, id, 0, 0}});
}

}  // namespace detail

/// The ray parameter below which two crossings are one (csg_spans.h): the
/// tree's tolerance plus the rounding of coordinates as large as the origin's,
/// in units of the ray's (not necessarily unit) direction.
PN_HOST_DEVICE inline float csgTieTolerance(const CsgSolid& solid, const Ray& ray) {
  const float world = solid.tolerance + gammaBound(16) * maxComponent(glm::abs(ray.origin));
  return world / glm::length(ray.direction);
}

namespace detail {

/// Runs the program; returns the list holding the result, which lives in
/// `storage` (uninitialised: only what the program writes is read).
PN_HOST_DEVICE inline const CsgSpanList* evaluateCsg(const CsgSolid& solid, const Ray& ray,
                                                    CsgSpanList (&storage)[kCsgMaxPendingLists + 1]) {
  const float eps = csgTieTolerance(solid, ray);
  CsgSpanList* stack[kCsgMaxPendingLists + 1];
  for (int i = 0; i <= kCsgMaxPendingLists; ++i) stack[i] = &storage[i];
  int top = 0;  // lists in use are stack[0 .. top); stack[top] is free
  const CsgInstruction* program = solid.program.data();
  const std::size_t steps = solid.program.size();
  for (std::size_t s = 0; s < steps; ++s) {
    const CsgInstruction in = program[s];
    if (in.step == CsgStep::PushLeaf) {
      if (top == kCsgMaxPendingLists) return nullptr;  // refused at load time; kept for memory safety
      csgLeafSpans(solid, in.leaf, ray, eps, *stack[top++]);
      continue;
    }
    if (top < 2) return nullptr;
    CsgSpanList* out = stack[top];
    const CsgSpanList& a = *stack[top - 2];
    const CsgSpanList& b = *stack[top - 1];
    if (in.step == CsgStep::Union) unionSpans(a, b, eps, *out);
    else if (in.step == CsgStep::Intersection) intersectSpans(a, b, eps, *out);
    else subtractSpans(a, b, eps, *out);
    // The result takes the accumulator's place; the two inputs' buffers are free again.
    stack[top] = stack[top - 2];
    stack[top - 2] = out;
    --top;
  }
  return top == 1 ? stack[0] : nullptr;
}

}  // namespace detail

/// The spans of the ray's whole line inside the solid, ascending and disjoint.
PN_HOST_DEVICE inline void csgSpans(const CsgSolid& solid, const Ray& ray, CsgSpanList& result) {
  CsgSpanList storage[kCsgMaxPendingLists + 1];
  const CsgSpanList* spans = detail::evaluateCsg(solid, ray, storage);
  result.count = 0;
  if (spans)
    for (int i = 0; i < spans->count; ++i) result.push(spans->spans[i]);
}

PN_HOST_DEVICE inline bool intersectCsg(const CsgSolid& solid, const Ray& ray, CsgHit& hit) {
  CsgSpanList storage[kCsgMaxPendingLists + 1];
  const CsgSpanList* spans = detail::evaluateCsg(solid, ray, storage);
  if (!spans) return false;
  for (int i = 0; i < spans->count; ++i) {
    for (int end = 0; end < 2; ++end) {
      const CsgCrossing& c = end == 0 ? spans->spans[i].enter : spans->spans[i].exit;
      if (c.t >= ray.tMax) return false;
      if (c.t > ray.tMin) {
        hit = {c.t, c.leaf, c.flipped != 0};
        return true;
      }
    }
  }
  return false;
}

/// Point in solid, the boundary counted as inside each leaf.
PN_HOST_DEVICE inline bool insideCsg(const CsgSolid& solid, const Vec3& p) {
  bool stack[kCsgMaxPendingLists];
  int top = 0;
  for (const CsgInstruction& in : solid.program) {
    if (in.step == CsgStep::PushLeaf) {
      if (top == kCsgMaxPendingLists) return false;
      const CsgLeaf& leaf = solid.leaves[in.leaf];
      const Vec3 local = leaf.identity ? p : leaf.leafFromWorld.point(p);
      stack[top++] = leaf.kind == CsgNodeKind::Torus  ? insideShape(leaf.torus, local)
                     : leaf.kind == CsgNodeKind::Mesh ? insideCsgMesh(solid.meshes[leaf.mesh], local)
                                                      : insideShape(leaf.shape, local);
      continue;
    }
    if (top < 2) return false;
    const bool a = stack[top - 2], b = stack[top - 1];
    stack[top - 2] = in.step == CsgStep::Union ? (a || b) : in.step == CsgStep::Intersection ? (a && b) : (a && !b);
    --top;
  }
  return top > 0 && stack[0];
}

/// The hit reprojected onto its leaf's surface, with the normal turned to
/// point out of the whole solid and the leaf's material.
PN_HOST_DEVICE inline CsgSurface csgSurface(const CsgSolid& solid, const Ray& ray, const CsgHit& hit) {
  const CsgLeaf& leaf = solid.leaves[hit.leaf];
  const Ray local = leaf.identity ? ray : leaf.leafFromWorld.ray(ray);
  // The normal passed in only breaks ties between faces; the surface point decides.
  const SpanPoint crossing{hit.t, Vec3(0.0f, 1.0f, 0.0f)};
  CsgSurface s;
  s.local = leaf.kind == CsgNodeKind::Torus  ? surfacePoint(leaf.torus, local, crossing)
            : leaf.kind == CsgNodeKind::Mesh ? csgMeshSurface(solid.meshes[leaf.mesh], local, hit.t)
                                             : surfacePoint(leaf.shape, local, crossing);
  if (hit.flipped) s.local.normal = -s.local.normal;
  s.leaf = hit.leaf;
  s.material = leaf.material;
  return s;
}

/// The surface's unit normal in the tree's space, pointing out of the solid.
PN_HOST_DEVICE inline Vec3 csgNormal(const CsgSolid& solid, const CsgSurface& s) {
  const CsgLeaf& leaf = solid.leaves[s.leaf];
  return leaf.identity ? s.local.normal : glm::normalize(leaf.worldFromLeaf.normal(s.local.normal));
}

}  // namespace penumbra
