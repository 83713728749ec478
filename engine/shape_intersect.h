#pragma once
// Exact ray/solid queries on the analytic shapes, dispatched on the tag so
// that Embree callbacks, csg/ and CUDA kernels share one implementation. All
// results are in the shape's own space; the callers apply instance transforms.
//
// Every shape is convex, so a line meets it in one span [enter, exit]. The
// span is what CSG combines; closestHit() is the tracer's query on top of it.
#include "engine/box_intersect.h"
#include "engine/cone_intersect.h"
#include "engine/cylinder_intersect.h"
#include "engine/plane_intersect.h"
#include "engine/sphere_intersect.h"

namespace penumbra {

/// The ray's span inside the solid, not clipped to [tMin, tMax]; false when
/// the ray's line misses it. enter.t <= exit.t; -inf / +inf for half-spaces
/// (and for a line inside a plane's solid all along). Normals are outward
/// unit normals in the shape's space.
PN_HOST_DEVICE inline bool intersectSpan(const Shape& s, const Ray& ray, SolidSpan& span) {
  switch (s.kind) {
    case ShapeKind::Sphere: return intersectSpan(s.sphere, ray, span);
    case ShapeKind::Box: return intersectSpan(s.box, ray, span);
    case ShapeKind::Cylinder: return intersectSpan(s.cylinder, ray, span);
    case ShapeKind::Cone: return intersectSpan(s.cone, ray, span);
    case ShapeKind::Plane: return intersectSpan(s.plane, ray, span);
  }
  return false;
}

/// The first boundary crossing with ray.tMin < t < ray.tMax: the span's enter
/// when in range, else its exit (a ray starting inside hits the exit).
PN_HOST_DEVICE inline bool closestHit(const Shape& s, const Ray& ray, SpanPoint& hit) {
  SolidSpan span;
  if (!intersectSpan(s, ray, span)) return false;
  if (ray.tMin < span.enter.t && span.enter.t < ray.tMax) {
    hit = span.enter;
    return true;
  }
  if (ray.tMin < span.exit.t && span.exit.t < ray.tMax) {
    hit = span.exit;
    return true;
  }
  return false;
}

/// The hit reprojected onto the surface, with a conservative per-axis bound
/// pError on its distance from the true surface (for offsetRayOrigin), the
/// outward normal and uv: sphere (phi/2pi, theta/pi), box face-local in [0,1]^2,
/// cylinder and cone (phi/2pi, height fraction) on the side and
/// (phi/2pi, radius fraction) on the caps, plane two tangent coordinates in
/// scene units. The surface nearest the point is used, so a hit whose normal
/// CSG has flipped gives the same point.
PN_HOST_DEVICE inline SurfacePoint surfacePoint(const Shape& s, const Ray& ray, const SpanPoint& hit) {
  switch (s.kind) {
    case ShapeKind::Sphere: return surfacePoint(s.sphere, ray, hit);
    case ShapeKind::Box: return surfacePoint(s.box, ray, hit);
    case ShapeKind::Cylinder: return surfacePoint(s.cylinder, ray, hit);
    case ShapeKind::Cone: return surfacePoint(s.cone, ray, hit);
    case ShapeKind::Plane: return surfacePoint(s.plane, ray, hit);
  }
  return {};
}

/// Conservative (a few ulps wide) bounds; a plane's are infinite on every axis.
PN_HOST_DEVICE inline Bounds3 shapeBounds(const Shape& s) {
  switch (s.kind) {
    case ShapeKind::Sphere: return shapeBounds(s.sphere);
    case ShapeKind::Box: return shapeBounds(s.box);
    case ShapeKind::Cylinder: return shapeBounds(s.cylinder);
    case ShapeKind::Cone: return shapeBounds(s.cone);
    case ShapeKind::Plane: return shapeBounds(s.plane);
  }
  return {};
}

/// Surface area including caps and faces; +inf for a plane.
PN_HOST_DEVICE inline float shapeArea(const Shape& s) {
  switch (s.kind) {
    case ShapeKind::Sphere: return shapeArea(s.sphere);
    case ShapeKind::Box: return shapeArea(s.box);
    case ShapeKind::Cylinder: return shapeArea(s.cylinder);
    case ShapeKind::Cone: return shapeArea(s.cone);
    case ShapeKind::Plane: return shapeArea(s.plane);
  }
  return 0.0f;
}

/// A point uniform over the whole surface (caps and faces included) with
/// pdfArea = 1 / area; a plane is not sampled (pdfArea 0).
PN_HOST_DEVICE inline AreaSample sampleShapeArea(const Shape& s, Vec2 u) {
  switch (s.kind) {
    case ShapeKind::Sphere: return sampleShapeArea(s.sphere, u);
    case ShapeKind::Box: return sampleShapeArea(s.box, u);
    case ShapeKind::Cylinder: return sampleShapeArea(s.cylinder, u);
    case ShapeKind::Cone: return sampleShapeArea(s.cone, u);
    case ShapeKind::Plane: return sampleShapeArea(s.plane, u);
  }
  return {};
}

/// Point in solid; the boundary counts as inside.
PN_HOST_DEVICE inline bool insideShape(const Shape& s, const Vec3& p) {
  switch (s.kind) {
    case ShapeKind::Sphere: return insideShape(s.sphere, p);
    case ShapeKind::Box: return insideShape(s.box, p);
    case ShapeKind::Cylinder: return insideShape(s.cylinder, p);
    case ShapeKind::Cone: return insideShape(s.cone, p);
    case ShapeKind::Plane: return insideShape(s.plane, p);
  }
  return false;
}

}  // namespace penumbra
