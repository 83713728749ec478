// firstSphereCrossing against closed-form roots and against the span query
// it stands in for (engine/shape_intersect.h's closestHit), bit for bit.
#include "raytrace/sphere_crossing.h"

#include <gtest/gtest.h>

#include <cstring>

#include "engine/rng.h"
#include "engine/shape_intersect.h"

namespace penumbra::test {
namespace {

TEST(SphereCrossing, RootsMatchClosedForm) {
  const Sphere s{Vec3(0, 0, -5), 1};
  float t = 0.0f;
  ASSERT_TRUE(firstSphereCrossing(s, Ray{Vec3(0), 0.0f, Vec3(0, 0, -1), kInfinity}, t));
  EXPECT_FLOAT_EQ(t, 4.0f);
  // Starting inside, heading away from the centre: the exit at x = 1.
  ASSERT_TRUE(firstSphereCrossing(s, Ray{Vec3(0.5f, 0, -5), 0.0f, Vec3(1, 0, 0), kInfinity}, t));
  EXPECT_FLOAT_EQ(t, 0.5f);
  // A direction of length 2 halves t.
  ASSERT_TRUE(firstSphereCrossing(s, Ray{Vec3(0.5f, 0, 0), 0.0f, Vec3(0, 0, -2), kInfinity}, t));
  EXPECT_FLOAT_EQ(t, (5.0f - std::sqrt(0.75f)) / 2.0f);
  // tMax before the sphere, tMin past both roots, and a line that misses.
  EXPECT_FALSE(firstSphereCrossing(s, Ray{Vec3(0), 0.0f, Vec3(0, 0, -1), 3.9f}, t));
  EXPECT_FALSE(firstSphereCrossing(s, Ray{Vec3(0), 6.1f, Vec3(0, 0, -1), kInfinity}, t));
  EXPECT_FALSE(firstSphereCrossing(s, Ray{Vec3(1.01f, 0, 0), 0.0f, Vec3(0, 0, -1), kInfinity}, t));
  // tMin between the roots: the exit.
  ASSERT_TRUE(firstSphereCrossing(s, Ray{Vec3(0), 4.5f, Vec3(0, 0, -1), kInfinity}, t));
  EXPECT_FLOAT_EQ(t, 6.0f);
}

TEST(SphereCrossing, SameBitsAsClosestHit) {
  Pcg32 rng(3, 9);
  auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * rng.nextFloat(); };
  int hits = 0;
  for (int i = 0; i < 200000; ++i) {
    const float scale = std::pow(10.0f, uniform(-3.0f, 5.0f));
    const Sphere s{Vec3(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)) * scale, uniform(0.1f, 2.0f) * scale};
    // Origins inside, near and far outside the sphere; tMin and tMax sometimes cut the span.
    const Vec3 origin = s.center + Vec3(uniform(-4, 4), uniform(-4, 4), uniform(-4, 4)) * s.radius;
    // Aimed at a point near the sphere, of random length.
    const Vec3 aim = s.center + Vec3(uniform(-1.5f, 1.5f), uniform(-1.5f, 1.5f), uniform(-1.5f, 1.5f)) * s.radius;
    const Vec3 direction = (aim - origin) * uniform(0.01f, 2.0f) / s.radius;
    const float tMin = rng.nextFloat() < 0.2f ? uniform(0.0f, 2.0f) : 0.0f;
    const float tMax = rng.nextFloat() < 0.2f ? uniform(0.0f, 4.0f) : kInfinity;
    const Ray ray{origin, tMin, direction, tMax};
    float t = -1.0f;
    SpanPoint reference;
    const bool crossed = firstSphereCrossing(s, ray, t);
    ASSERT_EQ(crossed, closestHit(Shape(s), ray, reference)) << i;
    if (!crossed) continue;
    ++hits;
    ASSERT_EQ(std::memcmp(&t, &reference.t, sizeof t), 0) << i << ": " << t << " against " << reference.t;
  }
  EXPECT_GT(hits, 50000) << "the rays must meet the spheres often enough to compare";
}

}  // namespace
}  // namespace penumbra::test
