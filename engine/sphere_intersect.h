#pragma once
// Ray/sphere spans in the form of Haines et al., "Precision Improvements for
// Ray/Sphere Intersection" (Ray Tracing Gems, ch. 7): the discriminant comes
// from the squared distance between the centre and the ray's line, and the
// near root from c/q, so neither cancels catastrophically for tiny spheres,
// huge spheres or far origins.
#include "engine/sampling.h"
#include "engine/shape.h"

namespace penumbra {

/// The two roots of a ray's line with a sphere, t0 <= t1, and what the
/// normals at them are computed from.
struct SphereRoots {
  float t0 = 0.0f, t1 = 0.0f;
  Vec3 foot{0.0f};          // the foot of the perpendicular from the centre onto the line
  float discOverA = 0.0f;   // (b'^2 - a c) / a, half a chord squared
  float a = 0.0f;           // |d|^2
};

PN_HOST_DEVICE inline bool sphereRoots(const Sphere& s, const Ray& ray, SphereRoots& roots) {
  const Vec3& d = ray.direction;
  const Vec3 f = ray.origin - s.center;
  const float a = glm::dot(d, d);
  const float halfB = glm::dot(f, d);
  const Vec3 foot = f - (halfB / a) * d;
  const float r2 = s.radius * s.radius;
  const float discOverA = r2 - glm::dot(foot, foot);
  if (discOverA < 0.0f) return false;
  const float c = glm::dot(f, f) - r2;
  const float q = -(halfB + std::copysign(std::sqrt(a * discOverA), halfB));
  float t0 = 0.0f, t1 = 0.0f;  // q = 0 only for a tangent ray through the origin
  if (q != 0.0f) {
    t0 = c / q;
    t1 = q / a;
  }
  if (t0 > t1) {
    const float swapped = t0;
    t0 = t1;
    t1 = swapped;
  }
  roots = {t0, t1, foot, discOverA, a};
  return true;
}

PN_HOST_DEVICE inline bool intersectSpan(const Sphere& s, const Ray& ray, SolidSpan& span) {
  SphereRoots r;
  if (!sphereRoots(s, ray, r)) return false;
  // Normals from the foot plus half the chord: accurate even when t*d is huge.
  const Vec3 halfChord = (std::sqrt(r.discOverA) / std::sqrt(r.a)) * ray.direction;
  span.enter = {r.t0, glm::normalize(r.foot - halfChord)};
  span.exit = {r.t1, glm::normalize(r.foot + halfChord)};
  return true;
}

/// uv = (phi / 2pi, theta / pi) with theta measured from +y (the world's up)
/// and phi = atan2(z, x) in [0, 2pi).
PN_HOST_DEVICE inline SurfacePoint surfacePoint(const Sphere& s, const Ray& ray, const SpanPoint& hit) {
  Vec3 local = ray.at(hit.t) - s.center;
  const float len = glm::length(local);
  // A point at the centre has no direction of its own; fall back on the hit's normal.
  local = len > 0.0f ? local * (s.radius / len) : hit.normal * s.radius;
  SurfacePoint sp;
  sp.p = s.center + local;
  // Reprojection bounds the radial error by gamma(5)|local| (pbrt-v4); adding
  // the centre rounds once more, relative to the result.
  sp.pError = gammaBound(5) * glm::abs(local) + gammaBound(2) * glm::abs(sp.p);
  sp.normal = local / s.radius;
  float phi = std::atan2(sp.normal.z, sp.normal.x);
  if (phi < 0.0f) phi += 2.0f * kPi;
  const float theta = std::acos(glm::clamp(sp.normal.y, -1.0f, 1.0f));
  sp.uv = Vec2(phi * (0.5f * kInvPi), theta * kInvPi);
  return sp;
}

PN_HOST_DEVICE inline Bounds3 shapeBounds(const Sphere& s) {
  const Vec3 r(s.radius * (1.0f + gammaBound(2)));
  Bounds3 b(s.center - r, s.center + r);
  // c -/+ r rounds to nearest; widen so that the box still holds the sphere.
  b.lower -= gammaBound(1) * glm::abs(b.lower);
  b.upper += gammaBound(1) * glm::abs(b.upper);
  return b;
}

PN_HOST_DEVICE inline float shapeArea(const Sphere& s) { return 4.0f * kPi * s.radius * s.radius; }

PN_HOST_DEVICE inline AreaSample sampleShapeArea(const Sphere& s, Vec2 u) {
  const Vec3 n = sampleUniformSphere(u);
  return {s.center + s.radius * n, n, 1.0f / shapeArea(s)};
}

PN_HOST_DEVICE inline bool insideShape(const Sphere& s, const Vec3& p) {
  const Vec3 d = p - s.center;
  return glm::dot(d, d) <= s.radius * s.radius;
}

}  // namespace penumbra
