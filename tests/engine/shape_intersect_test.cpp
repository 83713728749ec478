#include "engine/shape_intersect.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/rng.h"

namespace penumbra {
namespace {

constexpr float kTol = 1e-5f;

void expectVecNear(const Vec3& actual, const Vec3& expected, float tol = kTol) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.z, expected.z, tol);
}

SolidSpan spanOf(const Shape& s, const Vec3& o, const Vec3& d) {
  SolidSpan span{};
  EXPECT_TRUE(intersectSpan(s, Ray{o, 0.0f, d, kInfinity}, span));
  return span;
}

bool misses(const Shape& s, const Vec3& o, const Vec3& d) {
  SolidSpan span{};
  return !intersectSpan(s, Ray{o, 0.0f, d, kInfinity}, span);
}

// ---- Sphere -------------------------------------------------------------------------------------

TEST(Sphere, HitFromOutside) {
  const Shape s = Sphere{Vec3(0.0f), 1.0f};
  const SolidSpan span = spanOf(s, Vec3(0, 0, -5), Vec3(0, 0, 1));
  EXPECT_FLOAT_EQ(span.enter.t, 4.0f);
  EXPECT_FLOAT_EQ(span.exit.t, 6.0f);
  expectVecNear(span.enter.normal, Vec3(0, 0, -1));
  expectVecNear(span.exit.normal, Vec3(0, 0, 1));
}

TEST(Sphere, NormalAtKnownPoint) {
  // The ray parallel to z at x = 0.6 meets the unit sphere at (0.6, 0, -0.8).
  const Shape s = Sphere{Vec3(1, 2, 3), 1.0f};
  const SolidSpan span = spanOf(s, Vec3(1.6f, 2, -2), Vec3(0, 0, 1));
  EXPECT_NEAR(span.enter.t, 4.2f, kTol);
  expectVecNear(span.enter.normal, Vec3(0.6f, 0, -0.8f));
  expectVecNear(span.exit.normal, Vec3(0.6f, 0, 0.8f));
}

TEST(Sphere, DirectionLengthScalesT) {
  const Shape s = Sphere{Vec3(0.0f), 2.0f};
  const SolidSpan span = spanOf(s, Vec3(-10, 0, 0), Vec3(4, 0, 0));
  EXPECT_FLOAT_EQ(span.enter.t, 2.0f);
  EXPECT_FLOAT_EQ(span.exit.t, 3.0f);
}

TEST(Sphere, RayStartingInsideHitsExit) {
  const Shape s = Sphere{Vec3(0.0f), 1.0f};
  const SolidSpan span = spanOf(s, Vec3(0.0f), Vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(span.enter.t, -1.0f);
  EXPECT_FLOAT_EQ(span.exit.t, 1.0f);
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(s, Ray{Vec3(0.0f), 0.0f, Vec3(1, 0, 0), kInfinity}, hit));
  EXPECT_FLOAT_EQ(hit.t, 1.0f);
  expectVecNear(hit.normal, Vec3(1, 0, 0));
}

TEST(Sphere, GrazingAndMissing) {
  const Shape s = Sphere{Vec3(0.0f), 1.0f};
  const SolidSpan tangent = spanOf(s, Vec3(-5, 1, 0), Vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(tangent.enter.t, 5.0f);
  EXPECT_FLOAT_EQ(tangent.exit.t, 5.0f);
  expectVecNear(tangent.enter.normal, Vec3(0, 1, 0));
  EXPECT_TRUE(misses(s, Vec3(-5, 1.000001f, 0), Vec3(1, 0, 0)));
  EXPECT_TRUE(misses(s, Vec3(0, 2, -5), Vec3(0, 0, 1)));
}

TEST(Sphere, BehindTheRayIsNoHit) {
  const Shape s = Sphere{Vec3(0.0f), 1.0f};
  SpanPoint hit{};
  EXPECT_FALSE(closestHit(s, Ray{Vec3(0, 0, 5), 0.0f, Vec3(0, 0, 1), kInfinity}, hit));
  EXPECT_FALSE(closestHit(s, Ray{Vec3(0, 0, -5), 0.0f, Vec3(0, 0, 1), 3.9f}, hit));  // tMax short of it
  ASSERT_TRUE(closestHit(s, Ray{Vec3(0, 0, -5), 4.5f, Vec3(0, 0, 1), kInfinity}, hit));  // tMin past enter
  EXPECT_FLOAT_EQ(hit.t, 6.0f);
}

TEST(Sphere, SurfacePointUvAndNormal) {
  const Shape s = Sphere{Vec3(0.0f), 2.0f};
  const Ray alongX{Vec3(-5, 0, 0), 0.0f, Vec3(1, 0, 0), kInfinity};
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(s, alongX, hit));
  SurfacePoint sp = surfacePoint(s, alongX, hit);
  expectVecNear(sp.p, Vec3(-2, 0, 0));
  expectVecNear(sp.normal, Vec3(-1, 0, 0));
  EXPECT_NEAR(sp.uv.x, 0.5f, kTol);  // phi = pi
  EXPECT_NEAR(sp.uv.y, 0.5f, kTol);  // equator
  const Ray down{Vec3(0, 5, 0), 0.0f, Vec3(0, -1, 0), kInfinity};
  ASSERT_TRUE(closestHit(s, down, hit));
  sp = surfacePoint(s, down, hit);
  EXPECT_NEAR(sp.uv.y, 0.0f, kTol);  // the pole at +y
  const Ray alongMinusZ{Vec3(0, 0, 5), 0.0f, Vec3(0, 0, -1), kInfinity};
  ASSERT_TRUE(closestHit(s, alongMinusZ, hit));
  sp = surfacePoint(s, alongMinusZ, hit);
  EXPECT_NEAR(sp.uv.x, 0.25f, kTol);  // phi = atan2(z, x) = pi / 2
}

// ---- Box ----------------------------------------------------------------------------------------

const Shape kUnitBox = Box{Vec3(-1.0f), Vec3(1.0f)};

TEST(Box, HitFromOutsideEachAxis) {
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      Vec3 o(0.1f, -0.2f, 0.3f), d(0.0f);
      o[axis] = -5.0f * sign;
      d[axis] = sign;
      const SolidSpan span = spanOf(kUnitBox, o, d);
      EXPECT_FLOAT_EQ(span.enter.t, 4.0f);
      EXPECT_FLOAT_EQ(span.exit.t, 6.0f);
      Vec3 n(0.0f);
      n[axis] = -sign;
      EXPECT_EQ(span.enter.normal, n);
      EXPECT_EQ(span.exit.normal, -n);
    }
  }
}

TEST(Box, ObliqueEntersThroughTheRightFace) {
  // x = -3 + t, y = 0.4 t - 1: x-slab [2, 4], y-slab [0, 5].
  const SolidSpan span = spanOf(kUnitBox, Vec3(-3, -1, 0), Vec3(1, 0.4f, 0));
  EXPECT_FLOAT_EQ(span.enter.t, 2.0f);
  EXPECT_FLOAT_EQ(span.exit.t, 4.0f);
  EXPECT_EQ(span.enter.normal, Vec3(-1, 0, 0));
  EXPECT_EQ(span.exit.normal, Vec3(1, 0, 0));
}

TEST(Box, ThroughAnEdgeAndACorner) {
  // Touches only the edge x = -1, y = 1 at t = 2.
  const SolidSpan edge = spanOf(kUnitBox, Vec3(-3, 0.5f, 0), Vec3(1, 0.25f, 0));
  EXPECT_FLOAT_EQ(edge.enter.t, 2.0f);
  EXPECT_FLOAT_EQ(edge.exit.t, 2.0f);
  // The main diagonal enters at the corner (-1,-1,-1) and leaves at (1,1,1).
  const SolidSpan corner = spanOf(kUnitBox, Vec3(-2.0f), Vec3(1.0f));
  EXPECT_FLOAT_EQ(corner.enter.t, 1.0f);
  EXPECT_FLOAT_EQ(corner.exit.t, 3.0f);
  EXPECT_FLOAT_EQ(glm::length(corner.enter.normal), 1.0f);
  EXPECT_FLOAT_EQ(corner.enter.normal.x + corner.enter.normal.y + corner.enter.normal.z, -1.0f);
  EXPECT_FLOAT_EQ(corner.exit.normal.x + corner.exit.normal.y + corner.exit.normal.z, 1.0f);
  EXPECT_TRUE(misses(kUnitBox, Vec3(-3, 0.5001f, 0), Vec3(1, 0.25f, 0)));
}

TEST(Box, ParallelToAFace) {
  const SolidSpan inside = spanOf(kUnitBox, Vec3(-5, 0.3f, 0.2f), Vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(inside.enter.t, 4.0f);
  EXPECT_FLOAT_EQ(inside.exit.t, 6.0f);
  EXPECT_TRUE(misses(kUnitBox, Vec3(-5, 1.5f, 0), Vec3(1, 0, 0)));
  EXPECT_TRUE(misses(kUnitBox, Vec3(-5, 0, -1.0000001f), Vec3(1, 0, 0)));
}

TEST(Box, RayInThePlaneOfAFaceCountsAsInside) {
  const SolidSpan onTop = spanOf(kUnitBox, Vec3(-5, 1, 0), Vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(onTop.enter.t, 4.0f);
  EXPECT_FLOAT_EQ(onTop.exit.t, 6.0f);
  EXPECT_EQ(onTop.enter.normal, Vec3(-1, 0, 0));
  const SolidSpan alongEdge = spanOf(kUnitBox, Vec3(-1, 1, -7), Vec3(0, 0, 2));
  EXPECT_FLOAT_EQ(alongEdge.enter.t, 3.0f);
  EXPECT_FLOAT_EQ(alongEdge.exit.t, 4.0f);
}

TEST(Box, RayStartingInsideHitsExit) {
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(kUnitBox, Ray{Vec3(0.0f), 0.0f, Vec3(0, -0.5f, 0), kInfinity}, hit));
  EXPECT_FLOAT_EQ(hit.t, 2.0f);
  EXPECT_EQ(hit.normal, Vec3(0, -1, 0));
}

TEST(Box, SurfacePointSnapsOntoTheFace) {
  const Shape b = Box{Vec3(0, 0, 0), Vec3(2, 4, 8)};
  const Ray ray{Vec3(1, 1, -3), 0.0f, Vec3(0, 0.1f, 1), kInfinity};
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(b, ray, hit));
  const SurfacePoint sp = surfacePoint(b, ray, hit);
  EXPECT_EQ(sp.p.z, 0.0f);
  EXPECT_NEAR(sp.p.y, 1.3f, kTol);
  EXPECT_EQ(sp.normal, Vec3(0, 0, -1));
  EXPECT_NEAR(sp.uv.x, 0.5f, kTol);    // x across [0, 2]
  EXPECT_NEAR(sp.uv.y, 0.325f, kTol);  // y across [0, 4]
}

// ---- Cylinder -----------------------------------------------------------------------------------

const Shape kUpCylinder = Cylinder{Vec3(0, 0, 0), 1.0f, Vec3(0, 2, 0)};

TEST(Cylinder, SideHitFromOutside) {
  const SolidSpan span = spanOf(kUpCylinder, Vec3(-5, 1, 0), Vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(span.enter.t, 4.0f);
  EXPECT_FLOAT_EQ(span.exit.t, 6.0f);
  expectVecNear(span.enter.normal, Vec3(-1, 0, 0));
  expectVecNear(span.exit.normal, Vec3(1, 0, 0));
}

TEST(Cylinder, RayParallelToTheAxisHitsBothCaps) {
  const SolidSpan span = spanOf(kUpCylinder, Vec3(0.5f, 5, 0), Vec3(0, -1, 0));
  EXPECT_FLOAT_EQ(span.enter.t, 3.0f);
  EXPECT_FLOAT_EQ(span.exit.t, 5.0f);
  expectVecNear(span.enter.normal, Vec3(0, 1, 0));
  expectVecNear(span.exit.normal, Vec3(0, -1, 0));
  EXPECT_TRUE(misses(kUpCylinder, Vec3(1.5f, 5, 0), Vec3(0, -1, 0)));
  // On the side surface itself: the boundary counts as inside.
  const SolidSpan onSide = spanOf(kUpCylinder, Vec3(1, 5, 0), Vec3(0, -1, 0));
  EXPECT_FLOAT_EQ(onSide.enter.t, 3.0f);
  EXPECT_FLOAT_EQ(onSide.exit.t, 5.0f);
}

TEST(Cylinder, EntersSideLeavesThroughCap) {
  // x = -3 + t, y = 3 - t: side for t in [2, 4], slab for t in [1, 3].
  const SolidSpan span = spanOf(kUpCylinder, Vec3(-3, 3, 0), Vec3(1, -1, 0));
  EXPECT_NEAR(span.enter.t, 2.0f, kTol);
  EXPECT_NEAR(span.exit.t, 3.0f, kTol);
  expectVecNear(span.enter.normal, Vec3(-1, 0, 0));
  expectVecNear(span.exit.normal, Vec3(0, -1, 0));
}

TEST(Cylinder, GrazingTheSide) {
  const SolidSpan span = spanOf(kUpCylinder, Vec3(-5, 1, 1), Vec3(1, 0, 0));
  EXPECT_NEAR(span.enter.t, 5.0f, 1e-3f);
  EXPECT_NEAR(span.exit.t, 5.0f, 1e-3f);
  expectVecNear(span.enter.normal, Vec3(0, 0, 1), 1e-3f);
  EXPECT_TRUE(misses(kUpCylinder, Vec3(-5, 1, 1.0001f), Vec3(1, 0, 0)));
  EXPECT_TRUE(misses(kUpCylinder, Vec3(-5, 2.0001f, 0), Vec3(1, 0, 0)));  // just above the top cap
}

TEST(Cylinder, RayStartingInsideHitsExit) {
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(kUpCylinder, Ray{Vec3(0, 1, 0), 0.0f, Vec3(0, 0, 1), kInfinity}, hit));
  EXPECT_NEAR(hit.t, 1.0f, kTol);
  expectVecNear(hit.normal, Vec3(0, 0, 1));
  ASSERT_TRUE(closestHit(kUpCylinder, Ray{Vec3(0, 1, 0), 0.0f, Vec3(0, 1, 0), kInfinity}, hit));
  EXPECT_NEAR(hit.t, 1.0f, kTol);
  expectVecNear(hit.normal, Vec3(0, 1, 0));
}

// The local frame (x, axis, z) of an arbitrarily tilted cylinder: the
// axis-aligned answers carry over by rotation.
struct TiltedFrame {
  Vec3 origin{3, -2, 1};
  Vec3 axis = glm::normalize(Vec3(1, 2, 3));
  Vec3 x, z;
  TiltedFrame() { orthonormalBasis(axis, x, z); }
  Vec3 point(const Vec3& local) const { return origin + local.x * x + local.y * axis + local.z * z; }
  Vec3 vector(const Vec3& local) const { return local.x * x + local.y * axis + local.z * z; }
};

TEST(Cylinder, ArbitraryAxisMatchesTheAxisAlignedAnswers) {
  const TiltedFrame f;
  const Shape c = Cylinder{f.point(Vec3(0, 0, 0)), 1.0f, f.point(Vec3(0, 2, 0))};
  SolidSpan span = spanOf(c, f.point(Vec3(-5, 1, 0)), f.vector(Vec3(1, 0, 0)));
  EXPECT_NEAR(span.enter.t, 4.0f, 1e-5f);
  EXPECT_NEAR(span.exit.t, 6.0f, 1e-5f);
  expectVecNear(span.enter.normal, f.vector(Vec3(-1, 0, 0)));
  span = spanOf(c, f.point(Vec3(-3, 3, 0)), f.vector(Vec3(1, -1, 0)));
  EXPECT_NEAR(span.enter.t, 2.0f, 1e-5f);
  EXPECT_NEAR(span.exit.t, 3.0f, 1e-5f);
  expectVecNear(span.exit.normal, -f.axis);
  span = spanOf(c, f.point(Vec3(0.5f, 5, 0)), f.vector(Vec3(0, -1, 0)));  // along the axis
  EXPECT_NEAR(span.enter.t, 3.0f, 1e-5f);
  EXPECT_NEAR(span.exit.t, 5.0f, 1e-5f);
  expectVecNear(span.enter.normal, f.axis);
  EXPECT_TRUE(misses(c, f.point(Vec3(1.01f, 5, 0)), f.vector(Vec3(0, -1, 0))));
}

TEST(Cylinder, SurfacePointOnSideAndCap) {
  const Ray side{Vec3(-5, 0.5f, 0), 0.0f, Vec3(1, 0, 0), kInfinity};
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(kUpCylinder, side, hit));
  SurfacePoint sp = surfacePoint(kUpCylinder, side, hit);
  expectVecNear(sp.p, Vec3(-1, 0.5f, 0));
  expectVecNear(sp.normal, Vec3(-1, 0, 0));
  EXPECT_NEAR(sp.uv.y, 0.25f, kTol);  // height fraction
  const Ray cap{Vec3(0.5f, 5, 0), 0.0f, Vec3(0, -1, 0), kInfinity};
  ASSERT_TRUE(closestHit(kUpCylinder, cap, hit));
  sp = surfacePoint(kUpCylinder, cap, hit);
  expectVecNear(sp.p, Vec3(0.5f, 2, 0));
  expectVecNear(sp.normal, Vec3(0, 1, 0));
  EXPECT_NEAR(sp.uv.y, 0.5f, kTol);  // radius fraction on the cap
}

// ---- Cone ---------------------------------------------------------------------------------------

const Shape kUpCone = Cone{Vec3(0, 0, 0), 1.0f, Vec3(0, 1, 0), 0.0f};  // apex at y = 1
const Shape kFrustum = Cone{Vec3(0, 0, 0), 2.0f, Vec3(0, 1, 0), 1.0f};
const float kInvSqrt2 = 0.70710678f;

TEST(Cone, SideHitFromOutside) {
  const SolidSpan span = spanOf(kUpCone, Vec3(-5, 0.5f, 0), Vec3(1, 0, 0));  // radius 0.5 there
  EXPECT_NEAR(span.enter.t, 4.5f, kTol);
  EXPECT_NEAR(span.exit.t, 5.5f, kTol);
  expectVecNear(span.enter.normal, Vec3(-kInvSqrt2, kInvSqrt2, 0));
  expectVecNear(span.exit.normal, Vec3(kInvSqrt2, kInvSqrt2, 0));
  const SolidSpan frustum = spanOf(kFrustum, Vec3(-5, 0.5f, 0), Vec3(1, 0, 0));  // radius 1.5 there
  EXPECT_NEAR(frustum.enter.t, 3.5f, kTol);
  EXPECT_NEAR(frustum.exit.t, 6.5f, kTol);
  expectVecNear(frustum.enter.normal, Vec3(-kInvSqrt2, kInvSqrt2, 0));
}

TEST(Cone, ThroughTheBaseCapAndAlongTheAxis) {
  const SolidSpan span = spanOf(kUpCone, Vec3(0.2f, -5, 0), Vec3(0, 1, 0));
  EXPECT_NEAR(span.enter.t, 5.0f, kTol);
  EXPECT_NEAR(span.exit.t, 5.8f, kTol);  // radius 0.2 at y = 0.8
  expectVecNear(span.enter.normal, Vec3(0, -1, 0));
  expectVecNear(span.exit.normal, Vec3(kInvSqrt2, kInvSqrt2, 0));
  const SolidSpan axis = spanOf(kUpCone, Vec3(0, -5, 0), Vec3(0, 1, 0));  // leaves at the apex
  EXPECT_NEAR(axis.enter.t, 5.0f, kTol);
  EXPECT_NEAR(axis.exit.t, 6.0f, kTol);
}

TEST(Cone, TheOtherNappeIsNotPartOfTheSolid) {
  // y = 1.5 is above the apex: the double cone has radius 0.5 there, the solid nothing.
  EXPECT_TRUE(misses(kUpCone, Vec3(-5, 1.5f, 0), Vec3(1, 0, 0)));
  // A steep line through both nappes: x = 0.1 + 0.2 (y - 1). It enters the
  // base at t = 5 and leaves the side where x = 1 - y, t = 71/12; its stretch
  // in the upper nappe (y > 1) must not extend the span.
  const SolidSpan span = spanOf(kUpCone, Vec3(-1.1f, -5, 0), Vec3(0.2f, 1, 0));
  EXPECT_NEAR(span.enter.t, 5.0f, kTol);
  EXPECT_NEAR(span.exit.t, 71.0f / 12.0f, kTol);
  expectVecNear(span.exit.normal, Vec3(kInvSqrt2, kInvSqrt2, 0));
}

TEST(Cone, RayParallelToAGenerator) {
  // d = (-1, 1, 0) is parallel to the side's line from (1,0) to (0,1): the
  // quadratic term vanishes. Enters the base at t = 1, leaves the side at t = 1.25.
  const SolidSpan span = spanOf(kUpCone, Vec3(0.5f, -1, 0), Vec3(-1, 1, 0));
  EXPECT_NEAR(span.enter.t, 1.0f, kTol);
  EXPECT_NEAR(span.exit.t, 1.25f, kTol);
  expectVecNear(span.enter.normal, Vec3(0, -1, 0));
  expectVecNear(span.exit.normal, Vec3(-kInvSqrt2, kInvSqrt2, 0));
}

TEST(Cone, RayStartingInsideAndGrazing) {
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(kUpCone, Ray{Vec3(0, 0.25f, 0), 0.0f, Vec3(1, 0, 0), kInfinity}, hit));
  EXPECT_NEAR(hit.t, 0.75f, kTol);
  // Tangent to the side along a generator's perpendicular: y = 0.5, z = 0.5.
  const SolidSpan graze = spanOf(kUpCone, Vec3(-5, 0.5f, 0.5f), Vec3(1, 0, 0));
  EXPECT_NEAR(graze.enter.t, 5.0f, 2e-3f);
  EXPECT_NEAR(graze.exit.t, 5.0f, 2e-3f);
  EXPECT_TRUE(misses(kUpCone, Vec3(-5, 0.5f, 0.501f), Vec3(1, 0, 0)));
}

TEST(Cone, ArbitraryAxisMatchesTheAxisAlignedAnswers) {
  const TiltedFrame f;
  const Shape c = Cone{f.point(Vec3(0.0f)), 2.0f, f.point(Vec3(0, 1, 0)), 1.0f};
  const SolidSpan span = spanOf(c, f.point(Vec3(-5, 0.5f, 0)), f.vector(Vec3(1, 0, 0)));
  EXPECT_NEAR(span.enter.t, 3.5f, 1e-5f);
  EXPECT_NEAR(span.exit.t, 6.5f, 1e-5f);
  expectVecNear(span.enter.normal, f.vector(Vec3(-kInvSqrt2, kInvSqrt2, 0)));
}

TEST(Cone, SurfacePointOnTheSide) {
  const Ray ray{Vec3(-5, 0.5f, 0), 0.0f, Vec3(1, 0, 0), kInfinity};
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(kFrustum, ray, hit));
  const SurfacePoint sp = surfacePoint(kFrustum, ray, hit);
  expectVecNear(sp.p, Vec3(-1.5f, 0.5f, 0));
  expectVecNear(sp.normal, Vec3(-kInvSqrt2, kInvSqrt2, 0));
  EXPECT_NEAR(sp.uv.y, 0.5f, kTol);
}

// ---- Plane --------------------------------------------------------------------------------------

const Shape kGround = Plane{Vec3(0, 1, 0), 0.0f};  // the solid is y <= 0

TEST(Plane, HitFromOutsideAndInside) {
  const SolidSpan above = spanOf(kGround, Vec3(0, 5, 0), Vec3(0, -1, 0));
  EXPECT_FLOAT_EQ(above.enter.t, 5.0f);
  EXPECT_EQ(above.exit.t, kInfinity);
  EXPECT_EQ(above.enter.normal, Vec3(0, 1, 0));
  const SolidSpan below = spanOf(kGround, Vec3(0, -5, 0), Vec3(0, 2, 0));
  EXPECT_EQ(below.enter.t, -kInfinity);
  EXPECT_FLOAT_EQ(below.exit.t, 2.5f);
  EXPECT_EQ(below.exit.normal, Vec3(0, 1, 0));
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(kGround, Ray{Vec3(0, -5, 0), 0.0f, Vec3(0, 2, 0), kInfinity}, hit));
  EXPECT_FLOAT_EQ(hit.t, 2.5f);
}

TEST(Plane, ParallelRays) {
  EXPECT_TRUE(misses(kGround, Vec3(0, 1, 0), Vec3(1, 0, 0)));
  const SolidSpan inside = spanOf(kGround, Vec3(0, -1, 0), Vec3(1, 0, 0));
  EXPECT_EQ(inside.enter.t, -kInfinity);
  EXPECT_EQ(inside.exit.t, kInfinity);
  const SolidSpan onPlane = spanOf(kGround, Vec3(3, 0, 0), Vec3(0, 0, 1));
  EXPECT_EQ(onPlane.enter.t, -kInfinity);
  SpanPoint hit{};
  EXPECT_FALSE(closestHit(kGround, Ray{Vec3(0, -1, 0), 0.0f, Vec3(1, 0, 0), kInfinity}, hit));
}

TEST(Plane, TiltedPlaneAndSurfacePoint) {
  const Vec3 n = glm::normalize(Vec3(1, 2, 2));  // (1, 2, 2) / 3
  const Shape p = Plane{n, 3.0f};                // the plane x + 2y + 2z = 9
  const Ray ray{Vec3(0, 0, 0), 0.0f, Vec3(0, 0, 1), kInfinity};
  SpanPoint hit{};
  ASSERT_TRUE(closestHit(p, ray, hit));  // starts inside, leaves at z = 4.5
  EXPECT_NEAR(hit.t, 4.5f, kTol);
  const SurfacePoint sp = surfacePoint(p, ray, hit);
  EXPECT_NEAR(glm::dot(sp.p, n), 3.0f, 1e-6f);
  expectVecNear(sp.normal, n);
  Vec3 t, b;
  orthonormalBasis(n, t, b);
  EXPECT_NEAR(sp.uv.x, 4.5f * t.z, kTol);
  EXPECT_NEAR(sp.uv.y, 4.5f * b.z, kTol);
}

}  // namespace
}  // namespace penumbra
