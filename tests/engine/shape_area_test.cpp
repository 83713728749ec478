// Bounds, areas, uniform area sampling (by the centroid of the surface and
// the share of each face) and point-in-solid, against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/rng.h"
#include "engine/shape_intersect.h"

namespace penumbra {
namespace {

void expectBoundsNear(const Bounds3& b, const Vec3& lower, const Vec3& upper, float tol = 1e-5f) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(b.lower[i], lower[i]) << "axis " << i;  // conservative...
    EXPECT_GE(b.upper[i], upper[i]) << "axis " << i;
    EXPECT_NEAR(b.lower[i], lower[i], tol) << "axis " << i;  // ...and tight
    EXPECT_NEAR(b.upper[i], upper[i], tol) << "axis " << i;
  }
}

TEST(ShapeBounds, ClosedForms) {
  expectBoundsNear(shapeBounds(Shape(Sphere{Vec3(1, 2, 3), 0.5f})), Vec3(0.5f, 1.5f, 2.5f), Vec3(1.5f, 2.5f, 3.5f));
  expectBoundsNear(shapeBounds(Shape(Box{Vec3(-1, 0, 2), Vec3(3, 1, 4)})), Vec3(-1, 0, 2), Vec3(3, 1, 4));
  expectBoundsNear(shapeBounds(Shape(Cylinder{Vec3(0, 0, 0), 1.0f, Vec3(0, 2, 0)})), Vec3(-1, 0, -1), Vec3(1, 2, 1));
  // Axis (1,1,0)/sqrt2: each cap disc reaches r sqrt(1 - a_i^2) = r / sqrt2 along x and y, r along z.
  const float h = 0.70710678f;
  expectBoundsNear(shapeBounds(Shape(Cylinder{Vec3(0, 0, 0), 1.0f, Vec3(1, 1, 0)})), Vec3(-h, -h, -1),
                   Vec3(1 + h, 1 + h, 1));
  expectBoundsNear(shapeBounds(Shape(Cone{Vec3(0, 0, 0), 2.0f, Vec3(1, 1, 0), 0.0f})), Vec3(-2 * h, -2 * h, -2),
                   Vec3(2 * h, 2 * h, 2));
  expectBoundsNear(shapeBounds(Shape(Cone{Vec3(0, 0, 0), 1.0f, Vec3(0, 0, 3), 2.0f})), Vec3(-2, -2, 0),
                   Vec3(2, 2, 3));
  const Bounds3 plane = shapeBounds(Shape(Plane{Vec3(0, 1, 0), 0.0f}));
  EXPECT_EQ(plane.lower, Vec3(-kInfinity));
  EXPECT_EQ(plane.upper, Vec3(kInfinity));
}

TEST(ShapeBounds, HoldEverySurfaceSample) {
  const Shape shapes[] = {Sphere{Vec3(1e3f, 0, 0), 1e-2f}, Cylinder{Vec3(1, 2, 3), 0.3f, Vec3(-2, 5, 4)},
                          Cone{Vec3(-1, 0, 7), 1.5f, Vec3(2, -3, 1), 0.2f}};
  for (const Shape& s : shapes) {
    const Bounds3 b = shapeBounds(s);
    Pcg32 rng(5, 5);
    for (int i = 0; i < 5000; ++i) {
      const AreaSample as = sampleShapeArea(s, Vec2(rng.nextFloat(), rng.nextFloat()));
      EXPECT_TRUE(b.contains(as.p)) << "kind " << int(s.kind) << " sample " << i;
    }
  }
}

TEST(ShapeArea, ClosedForms) {
  EXPECT_NEAR(shapeArea(Shape(Sphere{Vec3(0.0f), 2.0f})), 16.0f * kPi, 1e-4f);
  EXPECT_NEAR(shapeArea(Shape(Box{Vec3(0.0f), Vec3(1, 2, 3)})), 22.0f, 1e-5f);
  // 2 pi r h + 2 pi r^2 with r = 1, h = 3.
  EXPECT_NEAR(shapeArea(Shape(Cylinder{Vec3(0.0f), 1.0f, Vec3(0, 3, 0)})), 8.0f * kPi, 1e-4f);
  // Cone r = 3, h = 4: slant 5, side pi r s = 15 pi, base 9 pi.
  EXPECT_NEAR(shapeArea(Shape(Cone{Vec3(0.0f), 3.0f, Vec3(0, 0, 4), 0.0f})), 24.0f * kPi, 1e-4f);
  // Frustum r0 = 4, r1 = 1, h = 4: slant 5, side pi (r0 + r1) s = 25 pi, caps 16 pi + pi.
  EXPECT_NEAR(shapeArea(Shape(Cone{Vec3(0.0f), 4.0f, Vec3(4, 0, 0), 1.0f})), 42.0f * kPi, 1e-4f);
  EXPECT_EQ(shapeArea(Shape(Plane{Vec3(0, 0, 1), 1.0f})), kInfinity);
}

struct SampleMoments {
  Vec3 mean{0.0f};
  float shareBase = 0.0f, shareTop = 0.0f;  // of samples whose normal is -axis / +axis
};

SampleMoments moments(const Shape& s, const Vec3& axis, int n) {
  Pcg32 rng(2024, 1);
  DVec3 sum(0.0);
  int base = 0, top = 0;
  for (int i = 0; i < n; ++i) {
    const AreaSample as = sampleShapeArea(s, Vec2(rng.nextFloat(), rng.nextFloat()));
    sum += DVec3(as.p);
    base += glm::dot(as.normal, axis) < -0.9999f;
    top += glm::dot(as.normal, axis) > 0.9999f;
  }
  return {Vec3(sum / double(n)), float(base) / float(n), float(top) / float(n)};
}

constexpr int kSamples = 400000;

TEST(SampleShapeArea, SphereAndBoxCentroids) {
  const SampleMoments sphere = moments(Sphere{Vec3(1, -2, 3), 2.0f}, Vec3(0, 1, 0), kSamples);
  EXPECT_NEAR(glm::length(sphere.mean - Vec3(1, -2, 3)), 0.0f, 0.01f);
  // Faces of the 1x2x3 box: z faces 2, x faces 6, y faces 3 each, of 22 in all.
  const SampleMoments box = moments(Box{Vec3(0.0f), Vec3(1, 2, 3)}, Vec3(0, 0, 1), kSamples);
  EXPECT_NEAR(glm::length(box.mean - Vec3(0.5f, 1, 1.5f)), 0.0f, 0.01f);
  EXPECT_NEAR(box.shareTop, 2.0f / 22.0f, 0.003f);
  EXPECT_NEAR(box.shareBase, 2.0f / 22.0f, 0.003f);
  const SampleMoments boxX = moments(Box{Vec3(0.0f), Vec3(1, 2, 3)}, Vec3(1, 0, 0), kSamples);
  EXPECT_NEAR(boxX.shareTop, 6.0f / 22.0f, 0.003f);
}

TEST(SampleShapeArea, CylinderCentroidAndCapShare) {
  // r = 1, h = 3: side 6 pi, caps pi each of 8 pi.
  const Vec3 axis = glm::normalize(Vec3(1, 2, 2));
  const SampleMoments m = moments(Cylinder{Vec3(1, 1, 1), 1.0f, Vec3(1, 1, 1) + 3.0f * axis}, axis, kSamples);
  EXPECT_NEAR(glm::length(m.mean - (Vec3(1, 1, 1) + 1.5f * axis)), 0.0f, 0.01f);
  EXPECT_NEAR(m.shareBase, 0.125f, 0.003f);
  EXPECT_NEAR(m.shareTop, 0.125f, 0.003f);
}

TEST(SampleShapeArea, ConeCentroid) {
  // Full cone r = 1, h = 1 along y: the lateral surface's centroid is at h/3,
  // its area pi sqrt2; the base (area pi) at 0. Combined: (sqrt2/3) / (sqrt2 + 1).
  const float s2 = std::sqrt(2.0f);
  const SampleMoments cone = moments(Cone{Vec3(0.0f), 1.0f, Vec3(0, 1, 0), 0.0f}, Vec3(0, 1, 0), kSamples);
  EXPECT_NEAR(cone.mean.y, (s2 / 3.0f) / (s2 + 1.0f), 0.004f);
  EXPECT_NEAR(cone.mean.x, 0.0f, 0.004f);
  EXPECT_NEAR(cone.shareBase, 1.0f / (s2 + 1.0f), 0.003f);
  // Frustum r0 = 2, r1 = 1, h = 1: side 3 pi sqrt2 with centroid h (r0 + 2 r1) / (3 (r0 + r1)) = 4/9,
  // base 4 pi at 0, top pi at 1.
  const SampleMoments fr = moments(Cone{Vec3(0.0f), 2.0f, Vec3(0, 1, 0), 1.0f}, Vec3(0, 1, 0), kSamples);
  const float total = 3.0f * s2 + 5.0f;
  EXPECT_NEAR(fr.mean.y, (3.0f * s2 * 4.0f / 9.0f + 1.0f) / total, 0.004f);
  EXPECT_NEAR(fr.shareBase, 4.0f / total, 0.003f);
  EXPECT_NEAR(fr.shareTop, 1.0f / total, 0.003f);
  // An inverted cone (apex at the base) puts the side's centroid at 2h/3.
  const SampleMoments inv = moments(Cone{Vec3(0.0f), 0.0f, Vec3(0, 3, 0), 1.0f}, Vec3(0, 1, 0), kSamples);
  const float side = std::sqrt(10.0f);  // pi r slant, slant sqrt(1 + 9)
  EXPECT_NEAR(inv.mean.y, (side * 2.0f + 3.0f) / (side + 1.0f), 0.01f);
}

TEST(SampleShapeArea, PlaneIsNotSampled) {
  const AreaSample as = sampleShapeArea(Shape(Plane{Vec3(0, 0, 1), 2.0f}), Vec2(0.5f));
  EXPECT_EQ(as.pdfArea, 0.0f);
  EXPECT_EQ(as.p, Vec3(0, 0, 2));
}

TEST(InsideShape, InsideOutsideAndBoundary) {
  const Shape sphere = Sphere{Vec3(0.0f), 1.0f};
  EXPECT_TRUE(insideShape(sphere, Vec3(0.5f, 0.5f, 0.5f)));
  EXPECT_TRUE(insideShape(sphere, Vec3(0, 1, 0)));  // boundary
  EXPECT_FALSE(insideShape(sphere, Vec3(0.6f, 0.6f, 0.6f)));

  const Shape box = Box{Vec3(0.0f), Vec3(1, 2, 3)};
  EXPECT_TRUE(insideShape(box, Vec3(0.5f, 1, 1)));
  EXPECT_TRUE(insideShape(box, Vec3(1, 2, 3)));  // corner
  EXPECT_FALSE(insideShape(box, Vec3(0.5f, 2.01f, 1)));

  const Shape cyl = Cylinder{Vec3(0.0f), 1.0f, Vec3(0, 2, 0)};
  EXPECT_TRUE(insideShape(cyl, Vec3(0.7f, 1.9f, 0.7f)));
  EXPECT_TRUE(insideShape(cyl, Vec3(1, 0, 0)));  // rim
  EXPECT_FALSE(insideShape(cyl, Vec3(0.72f, 1, 0.72f)));
  EXPECT_FALSE(insideShape(cyl, Vec3(0, -0.01f, 0)));

  const Shape cone = Cone{Vec3(0.0f), 1.0f, Vec3(0, 1, 0), 0.0f};
  EXPECT_TRUE(insideShape(cone, Vec3(0.45f, 0.5f, 0)));
  EXPECT_FALSE(insideShape(cone, Vec3(0.55f, 0.5f, 0)));
  EXPECT_FALSE(insideShape(cone, Vec3(0.0f, 1.5f, 0)));  // on the axis past the apex
  EXPECT_TRUE(insideShape(cone, Vec3(0.0f, 1.0f, 0)));   // the apex

  const Shape half = Plane{glm::normalize(Vec3(1, 1, 0)), 0.0f};
  EXPECT_TRUE(insideShape(half, Vec3(-1, 0, 5)));
  EXPECT_TRUE(insideShape(half, Vec3(1, -1, 5)));  // on the plane
  EXPECT_FALSE(insideShape(half, Vec3(0.1f, 0, 0)));
}

}  // namespace
}  // namespace penumbra
