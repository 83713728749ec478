// Shapes at tiny and huge scales seen from far away, checked against a
// long-double reference that shares nothing with the float code: the
// boundary is found by bisecting each solid's implicit function along the ray.
// Also bounds, areas, area sampling and point-in-solid.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/rng.h"
#include "engine/shape_intersect.h"

namespace penumbra {
namespace {

using LD = long double;
using LVec3 = glm::vec<3, LD>;

LVec3 ld(const Vec3& v) { return LVec3(v.x, v.y, v.z); }

struct FrustumCoordinates {
  LD z, height, side;  // side: signed distance to the slanted surface
};

FrustumCoordinates frustumCoordinates(const Shape& s, const LVec3& p) {
  const bool cyl = s.kind == ShapeKind::Cylinder;
  const LVec3 base = ld(cyl ? s.cylinder.base : s.cone.base), top = ld(cyl ? s.cylinder.top : s.cone.top);
  const LD r0 = cyl ? s.cylinder.radius : s.cone.baseRadius, r1 = cyl ? s.cylinder.radius : s.cone.topRadius;
  const LD h = glm::length(top - base);
  const LVec3 axis = (top - base) / h;
  const LD z = glm::dot(p - base, axis);
  const LD rho = glm::length((p - base) - z * axis);
  const LD side = (rho - (r0 + (r1 - r0) * z / h)) * h / std::sqrt(h * h + (r1 - r0) * (r1 - r0));
  return {z, h, side};
}

/// Signed: negative inside, and near a single face or the side it is the
/// distance to that surface.
LD implicitDistance(const Shape& s, const LVec3& p) {
  switch (s.kind) {
    case ShapeKind::Sphere: return glm::length(p - ld(s.sphere.center)) - LD(s.sphere.radius);
    case ShapeKind::Box: {
      const LVec3 below = ld(s.box.lower) - p, above = p - ld(s.box.upper);
      return glm::max(glm::max(glm::max(below.x, above.x), glm::max(below.y, above.y)), glm::max(below.z, above.z));
    }
    case ShapeKind::Cylinder:
    case ShapeKind::Cone: {
      const FrustumCoordinates f = frustumCoordinates(s, p);
      return glm::max(f.side, glm::max(-f.z, f.z - f.height));
    }
    case ShapeKind::Plane: return glm::dot(ld(s.plane.normal), p) - LD(s.plane.offset);
  }
  return 0;
}

/// True where two of the solid's bounding surfaces both pass within tol of p.
bool nearEdge(const Shape& s, const LVec3& p, LD tol) {
  int close = 0;
  switch (s.kind) {
    case ShapeKind::Box:
      for (int i = 0; i < 3; ++i)
        close += (std::fabs(p[i] - s.box.lower[i]) < tol) + (std::fabs(p[i] - s.box.upper[i]) < tol);
      break;
    case ShapeKind::Cylinder:
    case ShapeKind::Cone: {
      const FrustumCoordinates f = frustumCoordinates(s, p);
      close = (std::fabs(f.z) < tol || std::fabs(f.z - f.height) < tol) + (std::fabs(f.side) < tol);
      break;
    }
    default: break;
  }
  return close >= 2;
}

/// The parameter where the ray crosses the boundary between tOutside and tInside.
LD bisect(const Shape& s, const Ray& ray, LD tOutside, LD tInside) {
  const LVec3 o = ld(ray.origin), d = ld(ray.direction);
  for (int i = 0; i < 200; ++i) {
    const LD mid = 0.5L * (tOutside + tInside);
    (implicitDistance(s, o + mid * d) > 0 ? tOutside : tInside) = mid;
  }
  return 0.5L * (tOutside + tInside);
}

Vec3 randomUnit(Pcg32& rng) { return sampleUniformSphere(Vec2(rng.nextFloat(), rng.nextFloat())); }

/// A point well inside the solid and a length for the solid's size.
Vec3 interiorPoint(const Shape& s, Pcg32& rng, float& size) {
  const float a = rng.nextFloat(), b = rng.nextFloat();
  switch (s.kind) {
    case ShapeKind::Sphere: size = s.sphere.radius; return s.sphere.center + (0.6f * size * a) * randomUnit(rng);
    case ShapeKind::Box:
      size = glm::length(s.box.upper - s.box.lower);
      return glm::mix(s.box.lower, s.box.upper, Vec3(0.2f + 0.6f * a, 0.2f + 0.6f * b, 0.2f + 0.6f * rng.nextFloat()));
    case ShapeKind::Cylinder:
    case ShapeKind::Cone: {
      const bool cyl = s.kind == ShapeKind::Cylinder;
      const Vec3 base = cyl ? s.cylinder.base : s.cone.base, top = cyl ? s.cylinder.top : s.cone.top;
      const float r = cyl ? s.cylinder.radius : glm::min(s.cone.baseRadius, s.cone.topRadius) + 0.3f * s.cone.baseRadius;
      const Vec3 axis = glm::normalize(top - base);
      Vec3 t, bt;
      orthonormalBasis(axis, t, bt);
      size = glm::max(glm::length(top - base), r);
      return glm::mix(base, top, 0.3f + 0.3f * a) + (0.5f * r * b) * t;
    }
    case ShapeKind::Plane: size = 1.0f; return s.plane.normal * (s.plane.offset - 1.0f);
  }
  return Vec3(0.0f);
}

/// Rays from `distance` away aimed at interior points: the span's ends to
/// 1e-5 relative, the normals, and the reprojected point within its bound.
void checkFromAfar(const Shape& s, float distance, std::uint64_t seed) {
  Pcg32 rng(seed, 7);
  for (int i = 0; i < 200; ++i) {
    float size = 0.0f;
    const Vec3 target = interiorPoint(s, rng, size);
    const Vec3 origin = target + distance * randomUnit(rng);
    const Vec3 dir = glm::normalize(target - origin) * (0.5f + rng.nextFloat());
    const Ray ray{origin, 0.0f, dir, kInfinity};
    const LD tTarget = glm::length(ld(target) - ld(origin)) / glm::length(ld(dir));
    const LD enterRef = bisect(s, ray, 0, tTarget);
    const LD exitRef = bisect(s, ray, 2 * tTarget, tTarget);
    SolidSpan span{};
    ASSERT_TRUE(intersectSpan(s, ray, span)) << "kind " << int(s.kind) << " ray " << i;
    EXPECT_LT(std::fabs(span.enter.t - enterRef), 1e-5L * enterRef) << "kind " << int(s.kind) << " ray " << i;
    EXPECT_LT(std::fabs(span.exit.t - exitRef), 1e-5L * exitRef) << "kind " << int(s.kind) << " ray " << i;
    SpanPoint hit{};
    ASSERT_TRUE(closestHit(s, ray, hit));
    EXPECT_EQ(hit.t, span.enter.t);
    const SurfacePoint sp = surfacePoint(s, ray, hit);
    const LD offSurface = std::fabs(implicitDistance(s, ld(sp.p)));
    const float bound = glm::dot(glm::abs(sp.normal), sp.pError);
    EXPECT_LE(offSurface, LD(bound)) << "kind " << int(s.kind) << " ray " << i;
    EXPECT_LT(glm::length(sp.pError), 1e-5f * (size + glm::length(sp.p))) << "kind " << int(s.kind) << " ray " << i;
    // The normal's direction is limited by the float position of the line,
    // about eps * distance / size radians.
    // At an edge either face's normal is right.
    if (!nearEdge(s, ld(sp.p), 1e-3L * size)) {
      EXPECT_GT(glm::dot(sp.normal, span.enter.normal), 1.0f - 1e-3f) << "kind " << int(s.kind) << " ray " << i;
    }
    EXPECT_LT(glm::dot(sp.normal, dir), 0.0f) << "kind " << int(s.kind) << " ray " << i;
  }
}

/// Rays starting at interior points: the exit, and pError of the exit point.
void checkFromInside(const Shape& s, std::uint64_t seed) {
  Pcg32 rng(seed, 9);
  for (int i = 0; i < 200; ++i) {
    float size = 0.0f;
    const Vec3 origin = interiorPoint(s, rng, size);
    const Vec3 dir = randomUnit(rng);
    const Ray ray{origin, 0.0f, dir, kInfinity};
    SpanPoint hit{};
    ASSERT_TRUE(closestHit(s, ray, hit)) << "kind " << int(s.kind) << " ray " << i;
    const LD exitRef = bisect(s, ray, 4.0L * size, 0);
    // The float grid at the origin limits t too: a few ulps of |origin|.
    const LD slack = 1e-5L * size + 4.0L * std::numeric_limits<float>::epsilon() * glm::length(origin);
    EXPECT_LT(std::fabs(hit.t - exitRef), slack) << "kind " << int(s.kind) << " ray " << i;
    const SurfacePoint sp = surfacePoint(s, ray, hit);
    EXPECT_LE(std::fabs(implicitDistance(s, ld(sp.p))), LD(glm::dot(glm::abs(sp.normal), sp.pError))) << "kind " << int(s.kind) << " ray " << i;
  }
}

std::vector<Shape> shapesAt(float scale, const Vec3& where) {
  return {Sphere{where, scale},
          Box{where - scale * Vec3(1, 0.5f, 2), where + scale * Vec3(0.5f, 1, 0.25f)},
          Cylinder{where, 0.5f * scale, where + scale * glm::normalize(Vec3(1, 2, 3))},
          Cone{where, scale, where + 2.0f * scale * glm::normalize(Vec3(-2, 1, 0.5f)), 0.25f * scale},
          Cone{where, 0.5f * scale, where + scale * glm::normalize(Vec3(0, -1, 0.1f)), 0.0f}};
}

TEST(ShapePrecision, TinyShapesFromAfar) {
  for (const Shape& s : shapesAt(1e-3f, Vec3(0.25f, -0.5f, 0.125f))) checkFromAfar(s, 10.0f, 1);
}

TEST(ShapePrecision, HugeShapesFromAfar) {
  for (const Shape& s : shapesAt(1e5f, Vec3(3e5f, -1e5f, 2e5f))) checkFromAfar(s, 1e9f, 2);
}

TEST(ShapePrecision, TinyShapesFarFromTheWorldOrigin) {
  for (const Shape& s : shapesAt(1e-2f, Vec3(100.0f, -50.0f, 25.0f))) checkFromAfar(s, 10.0f, 3);
}

TEST(ShapePrecision, RaysStartingInside) {
  for (const Shape& s : shapesAt(1e-3f, Vec3(0.5f))) checkFromInside(s, 4);
  for (const Shape& s : shapesAt(1e5f, Vec3(-1e5f))) checkFromInside(s, 5);
  for (const Shape& s : shapesAt(1.0f, Vec3(0.0f))) checkFromInside(s, 6);
}

TEST(ShapePrecision, PlaneFromAfar) {
  const Shape p = Plane{glm::normalize(Vec3(1, -2, 0.5f)), 1e4f};
  Pcg32 rng(8, 1);
  for (int i = 0; i < 100; ++i) {
    const Vec3 origin = 1e6f * randomUnit(rng);
    const Vec3 dir = randomUnit(rng);
    SolidSpan span{};
    const Ray ray{origin, 0.0f, dir, kInfinity};
    ASSERT_TRUE(intersectSpan(p, ray, span));
    const bool entering = glm::dot(p.plane.normal, dir) < 0.0f;
    const SpanPoint hit = entering ? span.enter : span.exit;
    // The crossing itself is the closed form t = (offset - n.o) / n.d.
    const LD tRef = (LD(1e4f) - glm::dot(ld(p.plane.normal), ld(origin))) / glm::dot(ld(p.plane.normal), ld(dir));
    // s = n.o - offset is rounded at the scale of |o|: a few ulps of it, over n.d.
    const LD slack = 4.0L * std::numeric_limits<float>::epsilon() * (1e6L + 1e4L) /
                     std::fabs(glm::dot(ld(p.plane.normal), ld(dir)));
    EXPECT_LT(std::fabs(hit.t - tRef), 1e-5L * std::fabs(tRef) + slack);
    EXPECT_EQ(entering ? span.exit.t : span.enter.t, entering ? kInfinity : -kInfinity);
    EXPECT_EQ(insideShape(p, origin), !entering == (tRef > 0));
    if (!std::isfinite(hit.t)) continue;
    const SurfacePoint sp = surfacePoint(p, ray, hit);
    EXPECT_LE(std::fabs(implicitDistance(p, ld(sp.p))), LD(glm::dot(glm::abs(sp.normal), sp.pError)));
  }
}

/// Rays spawned from a hit with offsetRayOrigin must not find the surface
/// they leave: outwards a convex solid is never met again, inwards the hit is
/// the far side, not the point itself.
void checkSpawnedRays(const Shape& s, float distance, std::uint64_t seed) {
  Pcg32 rng(seed, 13);
  int inward = 0;
  for (int i = 0; i < 300; ++i) {
    float size = 0.0f;
    const Vec3 target = interiorPoint(s, rng, size);
    const Vec3 origin = target + distance * randomUnit(rng);
    const Ray ray{origin, 0.0f, target - origin, kInfinity};
    SpanPoint hit{};
    ASSERT_TRUE(closestHit(s, ray, hit));
    const SurfacePoint sp = surfacePoint(s, ray, hit);
    Vec3 t, b;
    orthonormalBasis(sp.normal, t, b);
    const Vec3 local = sampleUniformSphere(Vec2(rng.nextFloat(), rng.nextFloat()));
    const Vec3 w = local.x * t + local.y * b + local.z * sp.normal;
    const Ray spawned{offsetRayOrigin(sp.p, sp.pError, sp.normal, w), 0.0f, w, kInfinity};
    SpanPoint again{};
    const bool found = closestHit(s, spawned, again);
    if (local.z > 0.0f) {
      EXPECT_FALSE(found) << "kind " << int(s.kind) << " ray " << i << " t " << again.t;
    } else if (local.z < -0.3f && !nearEdge(s, ld(sp.p), 2e-2L * size)) {
      ++inward;
      ASSERT_TRUE(found) << "kind " << int(s.kind) << " ray " << i;
      EXPECT_GT(again.t, 1e-4f * size) << "kind " << int(s.kind) << " ray " << i;
    }
  }
  EXPECT_GT(inward, 30);
}

TEST(ShapePrecision, SpawnedRaysDoNotHitTheirOwnSurface) {
  for (float scale : {1e-3f, 1.0f, 1e5f}) {
    for (const Shape& s : shapesAt(scale, Vec3(3.0f * scale, -scale, 0.5f))) checkSpawnedRays(s, 10.0f * scale, 21);
  }
  for (const Shape& s : shapesAt(1e-2f, Vec3(100.0f, -50.0f, 25.0f))) checkSpawnedRays(s, 1.0f, 22);
}

TEST(ShapePrecision, AreaSamplesLieOnTheSurface) {
  for (float scale : {1e-3f, 1.0f, 1e5f}) {
    for (const Shape& s : shapesAt(scale, Vec3(scale))) {
      Pcg32 rng(11, 3);
      for (int i = 0; i < 2000; ++i) {
        const AreaSample as = sampleShapeArea(s, Vec2(rng.nextFloat(), rng.nextFloat()));
        EXPECT_LT(std::fabs(implicitDistance(s, ld(as.p))), 2e-6L * scale) << "kind " << int(s.kind);
        EXPECT_NEAR(glm::length(as.normal), 1.0f, 1e-5f);
        // Just outside along the normal is outside, just inside is inside.
        EXPECT_GT(implicitDistance(s, ld(as.p) + 1e-3L * scale * ld(as.normal)), 0) << "kind " << int(s.kind);
        if (!nearEdge(s, ld(as.p), 2e-3L * scale)) {
          EXPECT_LT(implicitDistance(s, ld(as.p) - 1e-3L * scale * ld(as.normal)), 0) << "kind " << int(s.kind);
        }
        EXPECT_FLOAT_EQ(as.pdfArea, 1.0f / shapeArea(s));
      }
    }
  }
}

}  // namespace
}  // namespace penumbra
