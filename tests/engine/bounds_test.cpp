#include "engine/bounds.h"

#include <gtest/gtest.h>

namespace penumbra {
namespace {

const Bounds3 kCube(Vec3(0.0f), Vec3(1.0f));

Interval slabsOf(const Vec3& o, const Vec3& d, float tMin = 0.0f, float tMax = kInfinity) {
  return slabs(kCube, Ray{o, tMin, d, tMax});
}

TEST(Bounds3, BasicsAndSurfaceArea) {
  Bounds3 b;
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.surfaceArea(), 0.0f);
  b.extend(Vec3(1, 2, 3));
  b.extend(Vec3(-1, 0, 4));
  EXPECT_EQ(b.lower, Vec3(-1, 0, 3));
  EXPECT_EQ(b.upper, Vec3(1, 2, 4));
  EXPECT_FLOAT_EQ(b.surfaceArea(), 2.0f * (2 * 2 + 2 * 1 + 1 * 2));
  EXPECT_TRUE(b.contains(Vec3(1, 2, 4)));  // closed
  EXPECT_FALSE(b.contains(Vec3(1.01f, 1, 3.5f)));
  EXPECT_EQ(Bounds3(Vec3(1, 0, 0), Vec3(0, 1, 1)).lower, Vec3(0.0f));  // corners in any order
  EXPECT_TRUE(kCube.intersect(Bounds3(Vec3(2.0f), Vec3(3.0f))).empty());
}

TEST(Slabs, HitAndMiss) {
  const Interval hit = slabsOf(Vec3(-1, 0.5f, 0.5f), Vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(hit.lo, 1.0f);
  EXPECT_NEAR(hit.hi, 2.0f, 1e-5f);
  EXPECT_GE(hit.hi, 2.0f);  // widened, never narrowed
  EXPECT_TRUE(slabsOf(Vec3(-1, 2, 0.5f), Vec3(1, 1, 0)).empty());
  EXPECT_TRUE(slabsOf(Vec3(2, 0.5f, 0.5f), Vec3(1, 0, 0)).empty());  // behind
}

TEST(Slabs, ParallelRays) {
  EXPECT_FALSE(slabsOf(Vec3(-1, 0.5f, 0.5f), Vec3(1, 0, 0)).empty());
  EXPECT_TRUE(slabsOf(Vec3(-1, 1.5f, 0.5f), Vec3(1, 0, 0)).empty());
  EXPECT_TRUE(slabsOf(Vec3(-1, -0.5f, 0.5f), Vec3(1, 0, 0)).empty());
}

TEST(Slabs, RayInThePlaneOfAFace) {
  // 0 * inf is NaN on that axis; the test keeps the other axes' range.
  const Interval lower = slabsOf(Vec3(-1, 0, 0.5f), Vec3(1, 0, 0));
  EXPECT_FALSE(lower.empty());
  EXPECT_FLOAT_EQ(lower.lo, 1.0f);
  EXPECT_FALSE(slabsOf(Vec3(-1, 1, 0.5f), Vec3(1, 0, 0)).empty());
}

TEST(Slabs, GrazingAnEdge) {
  // x = -1 + t, z = 1 - t meets the cube only on its edge x = 0, z = 0, at t = 1.
  const Interval edge = slabsOf(Vec3(-1, 0.5f, 1), Vec3(1, 0, -1));
  EXPECT_FALSE(edge.empty());
  EXPECT_FLOAT_EQ(edge.lo, 1.0f);
  EXPECT_TRUE(slabsOf(Vec3(-1, 0.5f, 0.999f), Vec3(1, 0, -1)).empty());
}

TEST(Slabs, OriginInsideAndRayExtent) {
  const Interval inside = slabsOf(Vec3(0.5f), Vec3(0, 0, -1));
  EXPECT_EQ(inside.lo, 0.0f);  // clipped to tMin
  EXPECT_NEAR(inside.hi, 0.5f, 1e-6f);
  EXPECT_TRUE(slabsOf(Vec3(-1, 0.5f, 0.5f), Vec3(1, 0, 0), 0.0f, 0.5f).empty());  // tMax short of the box
  EXPECT_TRUE(slabsOf(Vec3(-1, 0.5f, 0.5f), Vec3(1, 0, 0), 2.5f).empty());        // tMin past it
  const Interval clipped = slabsOf(Vec3(-1, 0.5f, 0.5f), Vec3(1, 0, 0), 1.5f, 1.75f);
  EXPECT_EQ(clipped.lo, 1.5f);
  EXPECT_EQ(clipped.hi, 1.75f);
}

}  // namespace
}  // namespace penumbra
