#include "csg/csg_intersect.h"

#include <gtest/gtest.h>

#include "csg_test_trees.h"
#include "engine/rng.h"

namespace penumbra {
namespace {

using namespace csg_test;

constexpr float kTol = 1e-5f;

Ray rayFrom(const Vec3& o, const Vec3& d, float tMin = 0.0f) { return Ray{o, tMin, d, kInfinity}; }

void expectSpans(const CsgSolid& solid, const Ray& ray, std::initializer_list<std::pair<float, float>> expected,
                 float tol = kTol) {
  CsgSpanList spans;
  csgSpans(solid, ray, spans);
  ASSERT_EQ(spans.count, int(expected.size()));
  int i = 0;
  for (const auto& [a, b] : expected) {
    EXPECT_NEAR(spans.spans[i].enter.t, a, tol) << "span " << i;
    EXPECT_NEAR(spans.spans[i].exit.t, b, tol) << "span " << i;
    ++i;
  }
}

struct Resolved {
  float t;
  Vec3 normal;
  MaterialId material;
};

Resolved hitOf(const CsgSolid& solid, const Ray& ray) {
  CsgHit hit{};
  EXPECT_TRUE(intersectCsg(solid, ray, hit));
  const CsgSurface s = csgSurface(solid, ray, hit);
  return {hit.t, csgNormal(solid, s), s.material};
}

void expectVecNear(const Vec3& a, const Vec3& b, float tol = kTol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(CsgIntersect, UnionIsOneSpanWithoutInteriorSurfaces) {
  const CsgSolid solid = compiled(twoSpheres(CsgOp::Union));
  expectSpans(solid, rayFrom(Vec3(-5, 0, 0), Vec3(1, 0, 0)), {{4.0f, 7.5f}});
  // From inside the overlap the first surface is the far side of the second sphere, x = 2.5.
  const Resolved h = hitOf(solid, rayFrom(Vec3(0.75f, 0, 0), Vec3(1, 0, 0)));
  EXPECT_NEAR(h.t, 1.75f, kTol);
  expectVecNear(h.normal, Vec3(1, 0, 0));
  EXPECT_EQ(h.material, 1u);
}

TEST(CsgIntersect, IntersectionIsTheLens) {
  const CsgSolid solid = compiled(twoSpheres(CsgOp::Intersection));
  expectSpans(solid, rayFrom(Vec3(-5, 0, 0), Vec3(1, 0, 0)), {{5.5f, 6.0f}});
  const Resolved h = hitOf(solid, rayFrom(Vec3(-5, 0, 0), Vec3(1, 0, 0)));
  expectVecNear(h.normal, Vec3(-1, 0, 0));  // the second sphere's near side, at x = 0.5
  EXPECT_EQ(h.material, 1u);
  // Off axis: at height y the lens spans x in [1.5 - sqrt(1 - y^2), sqrt(1 - y^2)].
  const float y = 0.3f, w = std::sqrt(1.0f - y * y);
  expectSpans(solid, rayFrom(Vec3(-5, y, 0), Vec3(1, 0, 0)), {{5.0f + 1.5f - w, 5.0f + w}});
}

TEST(CsgIntersect, DifferenceFlipsTheSubtractedSurface) {
  const CsgSolid solid = compiled(twoSpheres(CsgOp::Difference));
  expectSpans(solid, rayFrom(Vec3(-5, 0, 0), Vec3(1, 0, 0)), {{4.0f, 5.5f}});
  // From inside the remaining solid the exit is the cavity wall at x = 0.5,
  // whose outward normal (out of the result) points along +x.
  Resolved h = hitOf(solid, rayFrom(Vec3(0, 0, 0), Vec3(1, 0, 0)));
  EXPECT_NEAR(h.t, 0.5f, kTol);
  expectVecNear(h.normal, Vec3(1, 0, 0));
  EXPECT_EQ(h.material, 1u);  // the subtracted sphere's own material
  // From the other side the same wall faces the ray.
  h = hitOf(solid, rayFrom(Vec3(5, 0, 0), Vec3(-1, 0, 0)));
  EXPECT_NEAR(h.t, 4.5f, kTol);
  expectVecNear(h.normal, Vec3(1, 0, 0));
}

/// A = box [-1,1]^3 united with the sphere at (2,0,0) radius 1: x in [-1, 3] on the axis.
/// B = slab |x| <= 0.5 intersected with the sphere of radius 0.75: x in [-0.5, 0.5].
CsgTree nested(int levels) {
  CsgTree t;
  const std::uint32_t a = t.addOperation(
      CsgOp::Union, {t.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}, {}, 0), t.addShape(Sphere{Vec3(2, 0, 0), 1.0f}, {}, 0)});
  const std::uint32_t b = t.addOperation(CsgOp::Intersection, {t.addShape(Box{Vec3(-0.5f, -2, -2), Vec3(0.5f, 2, 2)}, {}, 1),
                                                              t.addShape(Sphere{Vec3(0.0f), 0.75f}, {}, 1)});
  std::uint32_t root = t.addOperation(CsgOp::Difference, {a, b});
  if (levels > 2) root = t.addOperation(CsgOp::Difference, {root, t.addShape(Sphere{Vec3(2, 0, 0), 0.5f}, {}, 2)});
  t.root = root;
  return t;
}

TEST(CsgIntersect, NestedTwoLevels) {
  const CsgSolid solid = compiled(nested(2));
  expectSpans(solid, rayFrom(Vec3(-5, 0, 0), Vec3(1, 0, 0)), {{4.0f, 4.5f}, {5.5f, 8.0f}});
  // At y = 0.7 the small sphere (radius 0.75) is only 2 * 0.27 wide, and the
  // sphere of A (half-width sqrt(0.51) there) no longer meets the box.
  const float w = std::sqrt(0.75f * 0.75f - 0.49f), s = std::sqrt(0.51f);
  expectSpans(solid, rayFrom(Vec3(-5, 0.7f, 0), Vec3(1, 0, 0)),
              {{4.0f, 5.0f - w}, {5.0f + w, 6.0f}, {7.0f - s, 7.0f + s}});
}

TEST(CsgIntersect, NestedThreeLevels) {
  const CsgSolid solid = compiled(nested(3));
  expectSpans(solid, rayFrom(Vec3(-5, 0, 0), Vec3(1, 0, 0)), {{4.0f, 4.5f}, {5.5f, 6.5f}, {7.5f, 8.0f}});
  const Resolved h = hitOf(solid, rayFrom(Vec3(-5, 0, 0), Vec3(1, 0, 0), 6.0f));
  EXPECT_NEAR(h.t, 6.5f, kTol);
  expectVecNear(h.normal, Vec3(1, 0, 0));  // the small sphere's near side, turned to face out of the result
  EXPECT_EQ(h.material, 2u);
}

TEST(CsgIntersect, TransformsOnInnerNodes) {
  // The lens of twoSpheres, scaled by 2, turned so that x goes to y, moved to x = 10:
  // the sphere centres land on (10, 0, 0) and (10, 3, 0), both of radius 2, the lens spans y in [1, 2].
  CsgTree t = twoSpheres(CsgOp::Intersection);
  t.transformSubtree(t.root, Transform::translate(Vec3(10, 0, 0)) * Transform::rotate(kPi / 2, Vec3(0, 0, 1)) *
                                 Transform::scale(Vec3(2.0f)));
  const CsgSolid solid = compiled(t);
  expectSpans(solid, rayFrom(Vec3(10, -5, 0), Vec3(0, 1, 0)), {{6.0f, 7.0f}}, 1e-4f);
  const Resolved h = hitOf(solid, rayFrom(Vec3(10, -5, 0), Vec3(0, 1, 0)));
  expectVecNear(h.normal, Vec3(0, -1, 0), 1e-4f);
  EXPECT_TRUE(insideCsg(solid, Vec3(10, 1.5f, 0)));
  EXPECT_FALSE(insideCsg(solid, Vec3(10, 0.5f, 0)));
  EXPECT_FALSE(insideCsg(solid, Vec3(1.5f, 0.0f, 0)));  // where the untransformed lens would be

  // A second transform deeper down composes under the first.
  CsgTree u = twoSpheres(CsgOp::Union);
  const std::uint32_t inner = u.root;
  u.root = u.addOperation(CsgOp::Union, {inner});
  u.transformSubtree(inner, Transform::translate(Vec3(0, 0, 4)));
  u.transformSubtree(u.root, Transform::scale(Vec3(1, 1, 0.5f)));
  const CsgSolid moved = compiled(u);
  // Centres at z = 2 now, squashed to half depth: z in [1.5, 2.5] on the first sphere's axis.
  expectSpans(moved, rayFrom(Vec3(0, 0, -5), Vec3(0, 0, 1)), {{6.5f, 7.5f}}, 1e-4f);
}

TEST(CsgIntersect, TorusLeafGivesTwoSpans) {
  CsgTree t;
  t.addOperation(CsgOp::Union, {t.addTorus(Torus{2.0f, 0.5f}, {}, 0)});
  expectSpans(compiled(t), rayFrom(Vec3(-5, 0, 0), Vec3(1, 0, 0)), {{2.5f, 3.5f}, {6.5f, 7.5f}});
  // Cut away the half x > 0.
  CsgTree half;
  half.addOperation(CsgOp::Difference, {half.addTorus(Torus{2.0f, 0.5f}, {}, 0),
                                        half.addShape(Box{Vec3(0, -1, -5), Vec3(5, 1, 5)}, {}, 0)});
  expectSpans(compiled(half), rayFrom(Vec3(-5, 0, 0), Vec3(1, 0, 0)), {{2.5f, 3.5f}});
}

TEST(CsgIntersect, HalfSpaceLeafCutsAHemisphere) {
  CsgTree t;
  t.addOperation(CsgOp::Intersection, {t.addShape(Sphere{Vec3(0.0f), 1.0f}, {}, 0),
                                       t.addShape(Plane{Vec3(0, 1, 0), 0.0f}, {}, 1)});
  const CsgSolid solid = compiled(t);
  expectSpans(solid, rayFrom(Vec3(0, 5, 0), Vec3(0, -1, 0)), {{5.0f, 6.0f}});
  const Resolved h = hitOf(solid, rayFrom(Vec3(0, 5, 0), Vec3(0, -1, 0)));
  expectVecNear(h.normal, Vec3(0, 1, 0));
  EXPECT_EQ(h.material, 1u);
  // An intersection's box is the overlap of its operands': the sphere's, not the half-space's infinite one.
  EXPECT_LE(solid.bounds.upper.x, 1.001f);
  EXPECT_GE(solid.bounds.lower.y, -1.001f);
}

TEST(CsgIntersect, ExtentLimitsTheHit) {
  const CsgSolid solid = compiled(twoSpheres(CsgOp::Union));
  CsgHit hit{};
  EXPECT_FALSE(intersectCsg(solid, Ray{Vec3(-5, 0, 0), 0.0f, Vec3(1, 0, 0), 3.9f}, hit));
  EXPECT_TRUE(intersectCsg(solid, Ray{Vec3(-5, 0, 0), 0.0f, Vec3(1, 0, 0), 4.1f}, hit));
  EXPECT_FALSE(intersectCsg(solid, Ray{Vec3(-5, 0, 0), 7.6f, Vec3(1, 0, 0), kInfinity}, hit));
}

// ---- Coincident surfaces -----------------------------------------------------------------------

/// Rays over a grid of origins on a plane above the tree, each slightly tilted.
template <class Check>
void forRaysFromAbove(float x0, float x1, float z0, float z1, Check check) {
  Pcg32 rng(11, 3);
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) {
      const float x = x0 + (x1 - x0) * (i + 0.5f) / 60.0f, z = z0 + (z1 - z0) * (j + 0.5f) / 60.0f;
      const Vec3 d(0.01f * (rng.nextFloat() - 0.5f), -1.0f, 0.01f * (rng.nextFloat() - 0.5f));
      check(Ray{Vec3(x, 3.0f, z), 0.0f, d, kInfinity});
    }
}

TEST(CsgCoincident, SolidMinusItselfIsEmpty) {
  const Transform turn = Transform::rotate(0.7f, Vec3(1, 2, 3));
  for (const Shape& shape : {Shape(Box{Vec3(-1.0f), Vec3(1.0f)}), Shape(Sphere{Vec3(0.0f), 1.0f}),
                             Shape(Cylinder{Vec3(0, -1, 0), 1.0f, Vec3(0, 1, 0)})}) {
    CsgTree t;
    // The same solid twice, placed by differently rounded but equal transforms.
    t.addOperation(CsgOp::Difference,
                   {t.addShape(shape, turn, 0),
                    t.addShape(shape,
                               Transform::translate(Vec3(0.1f)) * turn *
                                   Transform::translate(-turn.inverse().vector(Vec3(0.1f))),
                               1)});
    const CsgSolid solid = compiled(t);
    int hits = 0;
    forRaysFromAbove(-1.5f, 1.5f, -1.5f, 1.5f, [&](const Ray& r) {
      CsgHit h{};
      hits += intersectCsg(solid, r, h) ? 1 : 0;
    });
    EXPECT_EQ(hits, 0);
  }
}

TEST(CsgCoincident, TouchingBoxesUniteWithoutInnerFace) {
  CsgTree t;
  const Transform turn = Transform::rotate(0.3f, Vec3(0, 1, 1));
  t.addOperation(CsgOp::Union, {t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, 0),
                                t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, Transform::translate(Vec3(1, 0, 0)), 1)});
  t.transformSubtree(t.root, turn);
  const CsgSolid solid = compiled(t);
  const Transform back = turn.inverse();
  Pcg32 rng(5, 9);
  int crossings = 0;
  for (int i = 0; i < 4000; ++i) {
    // From inside either box towards anywhere: the hit is on the outer boundary of [0,2]x[0,1]^2.
    const Vec3 o(2.0f * rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
    const Vec3 d(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f);
    const Ray ray = turn.ray(Ray{o, 0.0f, d, kInfinity});
    const Resolved h = hitOf(solid, ray);
    const Vec3 p = back.point(ray.at(h.t));
    const float toOuter = std::min({std::fabs(p.x), std::fabs(p.x - 2), std::fabs(p.y), std::fabs(p.y - 1),
                                    std::fabs(p.z), std::fabs(p.z - 1)});
    EXPECT_LT(toOuter, 1e-4f);
    if ((o.x - 1.0f) * (o.x + h.t * d.x - 1.0f) < 0.0f) ++crossings;  // the ray went through x = 1
  }
  EXPECT_GT(crossings, 500);
}

TEST(CsgCoincident, CoplanarDifferenceLeavesNoSpeckle) {
  // Box [0,1]^3 minus a box sharing its top and bottom faces (y = 0, 1) that
  // removes x > 0.5, the whole tree turned so that no face is axis-aligned.
  CsgTree t;
  t.addOperation(CsgOp::Difference,
                 {t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, 0),
                  t.addShape(Box{Vec3(0, 0, -0.5f), Vec3(1, 1, 1.5f)}, Transform::translate(Vec3(0.5f, 0, 0)), 1)});
  const Transform turn = Transform::rotate(0.4f, Vec3(1, 0, 1));
  t.transformSubtree(t.root, turn);
  const CsgSolid solid = compiled(t);
  int speckles = 0, hits = 0;
  forRaysFromAbove(0.52f, 0.98f, 0.02f, 0.98f, [&](const Ray& r) {
    CsgHit h{};
    speckles += intersectCsg(solid, turn.ray(r), h) ? 1 : 0;
  });
  forRaysFromAbove(0.02f, 0.48f, 0.02f, 0.98f, [&](const Ray& r) {
    CsgHit h{};
    const Ray world = turn.ray(r);
    if (intersectCsg(solid, world, h) && std::fabs(turn.inverse().point(world.at(h.t)).y - 1.0f) < 1e-4f) ++hits;
  });
  EXPECT_EQ(speckles, 0);
  EXPECT_EQ(hits, 3600);  // where the top face remains, every ray finds it
}

// ---- Refraction through a CSG lens -------------------------------------------------------------

/// Snell's law in vector form: d and n unit, n facing the incoming ray, eta = n_from / n_to.
Vec3 refract(const Vec3& d, const Vec3& n, float eta) {
  const float cosIn = -glm::dot(n, d);
  const float k = 1.0f - eta * eta * (1.0f - cosIn * cosIn);
  EXPECT_GE(k, 0.0f);
  return glm::normalize(eta * d + (eta * cosIn - std::sqrt(k)) * n);
}

TEST(CsgLens, ParaxialFocusFollowsTheLensmakersEquation) {
  // A biconvex lens, the intersection of two spheres of radius 10 whose
  // centres sit at z = -8 and z = +8: vertices at z = +2 and z = -2, thickness
  // 4, glass of index 1.5. Light comes from +z (a distant point on the axis).
  const float radius = 10.0f, n = 1.5f, thickness = 4.0f;
  CsgTree t;
  t.addOperation(CsgOp::Intersection, {t.addShape(Sphere{Vec3(0, 0, -8), radius}, {}, 0),
                                       t.addShape(Sphere{Vec3(0, 0, 8), radius}, {}, 0)});
  // The whole lens turned and moved, to exercise transforms on the root.
  const Transform place = Transform::translate(Vec3(3, -1, 2)) * Transform::rotate(0.5f, Vec3(1, 1, 0));
  t.transformSubtree(t.root, place);
  const CsgSolid solid = compiled(t);

  // Thick lens: 1/f = (n-1) [1/R1 - 1/R2 + (n-1) d / (n R1 R2)], R1 = +10, R2 = -10;
  // the back focal distance from the exit vertex is f (1 - (n-1) d / (n R1)).
  const double r1 = radius, r2 = -radius;
  const double f = 1.0 / ((n - 1.0) * (1.0 / r1 - 1.0 / r2 + (n - 1.0) * thickness / (n * r1 * r2)));
  const double backFocus = f * (1.0 - (n - 1.0) * thickness / (n * r1));
  ASSERT_NEAR(backFocus, 9.2857, 1e-3);  // the formula as written by hand
  const double focusZ = -2.0 - backFocus;

  const Transform toLens = place.inverse();
  for (float height : {0.01f, 0.02f, 0.04f}) {
    Ray ray = place.ray(Ray{Vec3(height, 0, 50), 0.0f, Vec3(0, 0, -1), kInfinity});
    // Into the glass...
    CsgHit hit{};
    ASSERT_TRUE(intersectCsg(solid, ray, hit));
    CsgSurface s = csgSurface(solid, ray, hit);
    Vec3 normal = csgNormal(solid, s);
    ASSERT_LT(glm::dot(normal, ray.direction), 0.0f);  // entering: the normal faces the ray
    Vec3 inside = refract(glm::normalize(ray.direction), normal, 1.0f / n);
    // ... and out again: a ray starting inside the solid finds its exit.
    ray = Ray{ray.at(hit.t), 1e-4f, inside, kInfinity};
    ASSERT_TRUE(intersectCsg(solid, ray, hit));
    s = csgSurface(solid, ray, hit);
    normal = csgNormal(solid, s);
    ASSERT_GT(glm::dot(normal, ray.direction), 0.0f);  // leaving: the normal points along the ray
    const Vec3 out = refract(ray.direction, -normal, n);
    // Where the emerging ray crosses the axis, in the lens's own frame.
    const Vec3 p = toLens.point(ray.at(hit.t));
    const Vec3 d = toLens.vector(out);
    ASSERT_LT(d.x * p.x, 0.0f);  // converging
    const double z = double(p.z) - double(p.x) * double(d.z) / double(d.x);
    EXPECT_NEAR(z, focusZ, 0.01) << "ray height " << height;
  }
}

}  // namespace
}  // namespace penumbra
