#pragma once
// Analytic spheres that Embree intersects itself (RTC_GEOMETRY_TYPE_SPHERE_POINT):
// those whose transform is a similarity (rotation, mirror, uniform scale,
// translation), which maps a sphere onto a sphere. Embree's leaf test runs
// vectorised inside its traversal, where the user geometry pays a callback
// per candidate; every other shape and transform stays a user primitive.
// Embree 3.13.5's sphere BVH is a second traversal with leaves slower than
// our callback's test, so it only pays with many spheres (measured:
// bench/whitted.md, "Embree's native spheres").
//
// Embree only reports t. The shading record comes from reprojecting ray(t)
// onto the world-space sphere Embree traversed, so the point's error bound
// is the one engine/sphere_intersect.h's surfacePoint gives (the same
// arithmetic, minus the uv, which only textured materials read).
#include <cmath>

#include "engine/math.h"
#include "engine/shape.h"
#include "engine/transform.h"

namespace penumbra {

/// Relative tolerance on the squared column lengths and their dot products
/// of a matrix taken for a similarity: a few ulps, which a rotation built in
/// float passes, while any visible anisotropy fails.
inline constexpr float kSimilarityTolerance = 2e-6f;

/// The scale factor s of a similarity M = s Q (Q orthogonal), or 0 when the
/// linear part of `worldFromObject` is not one within kSimilarityTolerance.
inline float similarityScale(const Transform& worldFromObject) {
  const Mat3 m(worldFromObject.m);
  const float l0 = glm::dot(m[0], m[0]), l1 = glm::dot(m[1], m[1]), l2 = glm::dot(m[2], m[2]);
  const float mean = (l0 + l1 + l2) / 3.0f;
  if (!(mean > 0.0f) || !std::isfinite(mean)) return 0.0f;
  const float tolerance = kSimilarityTolerance * mean;
  const bool equalLengths =
      std::fabs(l0 - mean) <= tolerance && std::fabs(l1 - mean) <= tolerance && std::fabs(l2 - mean) <= tolerance;
  const bool orthogonal = std::fabs(glm::dot(m[0], m[1])) <= tolerance &&
                          std::fabs(glm::dot(m[0], m[2])) <= tolerance &&
                          std::fabs(glm::dot(m[1], m[2])) <= tolerance;
  const bool affine = worldFromObject.m[0][3] == 0.0f && worldFromObject.m[1][3] == 0.0f &&
                      worldFromObject.m[2][3] == 0.0f && worldFromObject.m[3][3] == 1.0f;
  return equalLengths && orthogonal && affine ? std::sqrt(mean) : 0.0f;
}

/// The world-space sphere a similarity makes of `object`; radius 0 when the
/// transform is not a similarity (the caller keeps the shape a user primitive).
inline Sphere worldSphere(const Sphere& object, const Transform& worldFromObject) {
  if (worldFromObject.isIdentity()) return object;
  const float scale = similarityScale(worldFromObject);
  if (!(scale > 0.0f)) return {Vec3(0.0f), 0.0f};
  return {worldFromObject.point(object.center), scale * object.radius};
}

/// A sphere hit reprojected onto the sphere: surfacePoint(Sphere, ...) of
/// engine/sphere_intersect.h without its uv (the same expressions, so the
/// same bits; tests/raytrace/native_spheres_test.cpp holds them equal).
inline SurfacePoint sphereHitPoint(const Sphere& s, const Ray& ray, float t, const Vec3& fallbackNormal) {
  Vec3 local = ray.at(t) - s.center;
  const float len = glm::length(local);
  local = len > 0.0f ? local * (s.radius / len) : fallbackNormal * s.radius;
  SurfacePoint sp;
  sp.p = s.center + local;
  sp.pError = gammaBound(5) * glm::abs(local) + gammaBound(2) * glm::abs(sp.p);
  sp.normal = local / s.radius;
  sp.uv = Vec2(0.0f);
  return sp;
}

/// The sphere's uv, (phi / 2pi, theta / pi) with theta from +y and
/// phi = atan2(z, x) in [0, 2pi), of a unit normal in the sphere's own space.
inline Vec2 sphereUv(const Vec3& objectNormal) {
  float phi = std::atan2(objectNormal.z, objectNormal.x);
  if (phi < 0.0f) phi += 2.0f * kPi;
  const float theta = std::acos(glm::clamp(objectNormal.y, -1.0f, 1.0f));
  return Vec2(phi * (0.5f * kInvPi), theta * kInvPi);
}

}  // namespace penumbra
