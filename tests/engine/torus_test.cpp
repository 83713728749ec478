#include "engine/torus.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/rng.h"

namespace penumbra {
namespace {

const Torus kTorus{2.0f, 0.5f};

int spansOf(const Vec3& o, const Vec3& d, SolidSpan spans[2]) { return intersectSpans(kTorus, Ray{o, 0.0f, d}, spans); }

/// Distance from p to the torus's core circle, minus the tube radius: 0 on the surface.
float surfaceDistance(const Vec3& p) {
  const float rho = std::sqrt(p.x * p.x + p.z * p.z);
  return std::sqrt((rho - 2.0f) * (rho - 2.0f) + p.y * p.y) - 0.5f;
}

TEST(Torus, RayThroughBothSidesOfTheTube) {
  SolidSpan spans[2];
  ASSERT_EQ(spansOf(Vec3(-5, 0, 0), Vec3(1, 0, 0), spans), 2);
  EXPECT_NEAR(spans[0].enter.t, 2.5f, 1e-5f);
  EXPECT_NEAR(spans[0].exit.t, 3.5f, 1e-5f);
  EXPECT_NEAR(spans[1].enter.t, 6.5f, 1e-5f);
  EXPECT_NEAR(spans[1].exit.t, 7.5f, 1e-5f);
  EXPECT_NEAR(spans[0].enter.normal.x, -1.0f, 1e-5f);
  EXPECT_NEAR(spans[0].exit.normal.x, 1.0f, 1e-5f);  // facing the hole
  EXPECT_NEAR(spans[1].enter.normal.x, -1.0f, 1e-5f);
  EXPECT_NEAR(spans[1].exit.normal.x, 1.0f, 1e-5f);
}

TEST(Torus, RayDownThroughTheTube) {
  SolidSpan spans[2];
  ASSERT_EQ(spansOf(Vec3(0, 5, 2), Vec3(0, -2, 0), spans), 1);  // direction of length 2: t halves
  EXPECT_NEAR(spans[0].enter.t, 2.25f, 1e-5f);
  EXPECT_NEAR(spans[0].exit.t, 2.75f, 1e-5f);
  EXPECT_NEAR(spans[0].enter.normal.y, 1.0f, 1e-5f);
  EXPECT_NEAR(spans[0].exit.normal.y, -1.0f, 1e-5f);
}

TEST(Torus, RayThroughTheHoleMisses) {
  SolidSpan spans[2];
  EXPECT_EQ(spansOf(Vec3(0, 5, 0), Vec3(0, -1, 0), spans), 0);
  EXPECT_EQ(spansOf(Vec3(-5, 0.6f, 0), Vec3(1, 0, 0), spans), 0);  // above the tube
}

TEST(Torus, RayStartingInsideTheTube) {
  SolidSpan spans[2];
  ASSERT_EQ(spansOf(Vec3(-2, 0, 0), Vec3(1, 0, 0), spans), 2);
  EXPECT_NEAR(spans[0].enter.t, -0.5f, 1e-5f);  // not clipped to the ray's extent
  EXPECT_NEAR(spans[0].exit.t, 0.5f, 1e-5f);
}

TEST(Torus, FarOriginOffCentreLine) {
  // At height 0.1 the tube's chord is 2 sqrt(0.25 - 0.01) wide around |x| = 2.
  SolidSpan spans[2];
  ASSERT_EQ(spansOf(Vec3(-1e4f, 0.1f, 0), Vec3(1, 0, 0), spans), 2);
  const float half = std::sqrt(0.24f);
  EXPECT_NEAR(spans[0].enter.t, 1e4f - 2.0f - half, 2e-3f);
  EXPECT_NEAR(spans[0].exit.t, 1e4f - 2.0f + half, 2e-3f);
  EXPECT_NEAR(spans[1].enter.t, 1e4f + 2.0f - half, 2e-3f);
  EXPECT_NEAR(spans[1].exit.t, 1e4f + 2.0f + half, 2e-3f);
}

TEST(Torus, RandomRaysLandOnTheSurface) {
  Pcg32 rng(7, 1);
  int spanCount = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 o(6.0f * rng.nextFloat() - 3.0f, 6.0f * rng.nextFloat() - 3.0f, 6.0f * rng.nextFloat() - 3.0f);
    const Vec3 d(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f);
    SolidSpan spans[2];
    const int n = spansOf(o, d, spans);
    for (int s = 0; s < n; ++s) {
      ++spanCount;
      const Ray ray{o, 0.0f, d};
      EXPECT_NEAR(surfaceDistance(ray.at(spans[s].enter.t)), 0.0f, 1e-4f);
      EXPECT_NEAR(surfaceDistance(ray.at(spans[s].exit.t)), 0.0f, 1e-4f);
      EXPECT_TRUE(insideShape(kTorus, ray.at(0.5f * (spans[s].enter.t + spans[s].exit.t))));
      if (s == 1) {
        EXPECT_FALSE(insideShape(kTorus, ray.at(0.5f * (spans[0].exit.t + spans[1].enter.t))));
      }
    }
  }
  EXPECT_GT(spanCount, 200);  // the sample actually exercised the solver
}

TEST(Torus, InsideAndSurfacePoint) {
  EXPECT_TRUE(insideShape(kTorus, Vec3(2, 0, 0)));
  EXPECT_TRUE(insideShape(kTorus, Vec3(0, 0.49f, -2)));
  EXPECT_FALSE(insideShape(kTorus, Vec3(0, 0.51f, -2)));
  EXPECT_FALSE(insideShape(kTorus, Vec3(0, 0, 0)));
  const Ray ray{Vec3(-5, 0.3f, 0), 0.0f, Vec3(1, 0, 0)};
  SolidSpan spans[2];
  ASSERT_EQ(intersectSpans(kTorus, ray, spans), 2);
  const SurfacePoint sp = surfacePoint(kTorus, ray, spans[0].enter);
  EXPECT_NEAR(surfaceDistance(sp.p), 0.0f, 1e-6f);
  EXPECT_NEAR(sp.normal.y, 0.6f, 1e-5f);  // (p - core) / r = (-0.4, 0.3, 0) / 0.5
  EXPECT_NEAR(sp.normal.x, -0.8f, 1e-5f);
  const Bounds3 b = shapeBounds(kTorus);
  EXPECT_GE(b.upper.x, 2.5f);
  EXPECT_GE(b.upper.y, 0.5f);
  EXPECT_LE(b.upper.y, 0.5001f);
}

}  // namespace
}  // namespace penumbra
