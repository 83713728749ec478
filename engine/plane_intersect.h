#pragma once
// The half-space dot(n, p) <= offset. A line crosses its boundary once or,
// parallel to it, never: then it is inside for all t or for none.
#include "engine/shape.h"

namespace penumbra {

PN_HOST_DEVICE inline bool intersectSpan(const Plane& pl, const Ray& ray, SolidSpan& span) {
  const float signedHeight = glm::dot(pl.normal, ray.origin) - pl.offset;  // > 0 outside
  const float approach = glm::dot(pl.normal, ray.direction);
  // The ends at infinity have no surface; their "normals" point along the
  // line outwards, as on a sphere of infinite radius.
  const Vec3 forward = glm::normalize(ray.direction);
  if (approach == 0.0f) {
    if (signedHeight > 0.0f) return false;
    span.enter = {-kInfinity, -forward};
    span.exit = {kInfinity, forward};
    return true;
  }
  const float t = -signedHeight / approach;
  if (approach < 0.0f) {
    span.enter = {t, pl.normal};
    span.exit = {kInfinity, forward};
  } else {
    span.enter = {-kInfinity, -forward};
    span.exit = {t, pl.normal};
  }
  return true;
}

/// uv: the coordinates along the tangent and bitangent of orthonormalBasis(normal), in scene units.
PN_HOST_DEVICE inline SurfacePoint surfacePoint(const Plane& pl, const Ray& ray, const SpanPoint& hit) {
  const Vec3 p = ray.at(hit.t);
  SurfacePoint sp;
  // Drop the residual height along the normal onto the plane.
  sp.p = p - (glm::dot(pl.normal, p) - pl.offset) * pl.normal;
  sp.pError = gammaBound(6) * (glm::abs(sp.p) + Vec3(std::fabs(pl.offset)));
  sp.normal = pl.normal;
  Vec3 tangent, bitangent;
  orthonormalBasis(pl.normal, tangent, bitangent);
  sp.uv = Vec2(glm::dot(sp.p, tangent), glm::dot(sp.p, bitangent));
  return sp;
}

PN_HOST_DEVICE inline Bounds3 shapeBounds(const Plane&) {
  Bounds3 b;
  b.lower = Vec3(-kInfinity);
  b.upper = Vec3(kInfinity);
  return b;
}

PN_HOST_DEVICE inline float shapeArea(const Plane&) { return kInfinity; }

/// A plane has no uniform area density; the sample is a point on it with pdf 0.
PN_HOST_DEVICE inline AreaSample sampleShapeArea(const Plane& pl, Vec2) {
  return {pl.offset * pl.normal, pl.normal, 0.0f};
}

PN_HOST_DEVICE inline bool insideShape(const Plane& pl, const Vec3& p) {
  return glm::dot(pl.normal, p) <= pl.offset;
}

}  // namespace penumbra
