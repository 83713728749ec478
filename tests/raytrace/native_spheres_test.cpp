// Spheres as Embree's own sphere primitives (raytrace/native_spheres.h):
// which transforms qualify, hits against closed forms (from outside, from
// inside with the centre behind, under a similarity), uv in the sphere's own
// frame, the shading record against engine/sphere_intersect.h's, and rays
// leaving the surface at scales 1e-3 to 1e5, for the native spheres and the
// user geometry alike.
#include "raytrace/native_spheres.h"

#include <gtest/gtest.h>

#include <cstring>

#include "engine/rng.h"
#include "engine/sphere_intersect.h"
#include "raytrace/embree_scene.h"
#include "raytrace/test_scenes.h"

namespace penumbra::test {
namespace {

EmbreeBuildOptions native() {
  EmbreeBuildOptions o;
  o.nativeSphereMinimum = 0;
  return o;
}

EmbreeBuildOptions userGeometry() {
  EmbreeBuildOptions o;
  o.nativeSphereMinimum = std::size_t(-1);
  return o;
}

std::unique_ptr<EmbreeScene> buildOrDie(const Scene& scene, EmbreeBuildOptions options) {
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene, options);
  EXPECT_TRUE(built.ok()) << (built.ok() ? "" : built.error().message);
  return built.ok() ? std::move(built).value() : nullptr;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameBits(const Vec3& a, const Vec3& b) { return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.z, b.z); }

TEST(NativeSpheres, SimilarityScaleOfTransforms) {
  EXPECT_EQ(similarityScale(Transform{}), 1.0f);
  EXPECT_NEAR(similarityScale(Transform::translate(Vec3(1, 2, 3)) * Transform::rotate(radians(40), Vec3(1, 2, 3)) *
                              Transform::scale(Vec3(2))),
              2.0f, 1e-6f);
  EXPECT_NEAR(similarityScale(Transform::scale(Vec3(-3, 3, 3))), 3.0f, 1e-6f) << "a mirror keeps a sphere a sphere";
  EXPECT_EQ(similarityScale(Transform::scale(Vec3(1, 1, 4))), 0.0f);
  EXPECT_EQ(similarityScale(Transform::scale(Vec3(1, 1, 1.0001f))), 0.0f) << "a visible stretch";
  Mat4 shear(1.0f);
  shear[1][0] = 0.5f;  // x += 0.5 y
  EXPECT_EQ(similarityScale(Transform(shear)), 0.0f);
  Mat4 projective(1.0f);
  projective[0][3] = 0.1f;
  EXPECT_EQ(similarityScale(Transform(projective)), 0.0f);
}

TEST(NativeSpheres, WorldSphereOfASimilarity) {
  const Transform w = Transform::translate(Vec3(1, 2, -10)) * Transform::rotate(radians(40), Vec3(1, 2, 3)) *
                      Transform::scale(Vec3(2));
  const Sphere s = worldSphere(Sphere{Vec3(0.5f, 0, 0), 1.5f}, w);
  EXPECT_NEAR(s.radius, 3.0f, 1e-5f);
  const Vec3 expected = w.point(Vec3(0.5f, 0, 0));
  EXPECT_NEAR(glm::length(s.center - expected), 0.0f, 1e-5f);
  EXPECT_EQ(worldSphere(Sphere{Vec3(0), 1}, Transform::scale(Vec3(1, 2, 1))).radius, 0.0f);
}

/// Traces `ray` against a scene holding only `sphere` under `w`, both ways, and checks t, p and the normal.
void expectSphereHit(const Sphere& sphere, const Transform& w, const Ray& ray, float t, Vec3 normal,
                     std::size_t expectedNative) {
  Scene scene;
  addShape(scene, sphere, addDiffuse(scene, "white", Rgb(0.5f)), w);
  for (const bool useNative : {true, false}) {
    const auto es = buildOrDie(scene, useNative ? native() : userGeometry());
    ASSERT_TRUE(es);
    EXPECT_EQ(es->nativeSphereCount(), useNative ? expectedNative : 0u);
    RayHit hit;
    ASSERT_TRUE(es->intersect(ray, hit)) << "native " << useNative;
    EXPECT_NEAR(hit.t, t, 1e-5f * std::max(1.0f, t)) << "native " << useNative;
    const SurfaceHit s = es->surface(ray, hit);
    EXPECT_NEAR(glm::length(s.p - ray.at(t)), 0.0f, 1e-5f * std::max(1.0f, t)) << "native " << useNative;
    EXPECT_NEAR(glm::length(s.ng - normal), 0.0f, 1e-5f) << "native " << useNative;
    EXPECT_NEAR(glm::length(glm::normalize(hit.ng) - normal), 0.0f, 1e-5f) << "native " << useNative;
    EXPECT_EQ(s.kind, SurfaceKind::Shape);
    EXPECT_EQ(s.object, 0u);
    EXPECT_EQ(s.frontFace, glm::dot(ray.direction, normal) < 0.0f);
    EXPECT_TRUE(es->occluded(ray));
  }
}

TEST(NativeSpheres, HitsMatchClosedForm) {
  const Sphere s{Vec3(0, 0, -5), 1};
  expectSphereHit(s, {}, Ray{Vec3(0), 0.0f, Vec3(0, 0, -1), kInfinity}, 4.0f, Vec3(0, 0, 1), 1);
  expectSphereHit(s, {}, Ray{Vec3(0.5f, 0, 0), 0.0f, Vec3(0, 0, -1), kInfinity}, 5.0f - std::sqrt(0.75f),
                  Vec3(0.5f, 0, std::sqrt(0.75f)), 1);
  // From inside with the centre behind the origin, as a ray leaving a glass
  // ball's back half does: the exit at x = 1.
  expectSphereHit(s, {}, Ray{Vec3(0.5f, 0, -5), 0.0f, Vec3(1, 0, 0), kInfinity}, 0.5f, Vec3(1, 0, 0), 1);
  // From inside towards the centre: the far side.
  expectSphereHit(s, {}, Ray{Vec3(0.5f, 0, -5), 0.0f, Vec3(-1, 0, 0), kInfinity}, 1.5f, Vec3(-1, 0, 0), 1);
}

TEST(NativeSpheres, SimilarityAndEllipsoidMatchClosedForm) {
  // A unit sphere scaled by 2, turned about a skew axis, moved to (1, 2, -10): radius 2 there.
  const Transform w = Transform::translate(Vec3(1, 2, -10)) * Transform::rotate(radians(40), Vec3(1, 2, 3)) *
                      Transform::scale(Vec3(2));
  expectSphereHit(Sphere{Vec3(0), 1}, w, Ray{Vec3(2, 2, 0), 0.0f, Vec3(0, 0, -1), kInfinity}, 10.0f - std::sqrt(3.0f),
                  Vec3(0.5f, 0, std::sqrt(3.0f) / 2), 1);
  // Semi-axes (1, 1, 4): stays a user primitive; x = 0.5 meets it at z / 4 = sqrt(0.75).
  const Transform e = Transform::translate(Vec3(0, 0, -10)) * Transform::scale(Vec3(1, 1, 4));
  const float z = 4.0f * std::sqrt(0.75f);
  expectSphereHit(Sphere{Vec3(0), 1}, e, Ray{Vec3(0.5f, 0, 0), 0.0f, Vec3(0, 0, -1), kInfinity}, 10.0f - z,
                  glm::normalize(Vec3(0.5f, 0, z / 16)), 0);
}

TEST(NativeSpheres, UvIsInTheSpheresOwnFrameAndOnlyForTextures) {
  // Turned 90 degrees about z: object +x points along world +y, object +y (the pole, v = 0) along world -x.
  Scene scene;
  Material textured;
  textured.diffuseTexture = 0;  // surface() only looks at the index
  const MaterialId t = scene.addMaterial("textured", textured);
  const MaterialId plain = addDiffuse(scene, "plain", Rgb(0.5f));
  const Transform turn = Transform::translate(Vec3(0, 0, -5)) * Transform::rotate(radians(90), Vec3(0, 0, 1));
  addShape(scene, Sphere{Vec3(0), 1}, t, turn);
  addShape(scene, Sphere{Vec3(0), 1}, plain, Transform::translate(Vec3(0, 0, 5)));
  for (const bool useNative : {true, false}) {
    const auto es = buildOrDie(scene, useNative ? native() : userGeometry());
    ASSERT_TRUE(es);
    RayHit hit;
    // World -x side of the first ball: object +y, theta 0.
    const Ray toPole{Vec3(-3, 0, -5), 0.0f, Vec3(1, 0, 0), kInfinity};
    ASSERT_TRUE(es->intersect(toPole, hit));
    EXPECT_NEAR(es->surface(toPole, hit).uv.y, 0.0f, 1e-3f) << "native " << useNative;
    // World +y side: object +x, phi 0 and theta pi / 2.
    const Ray toEquator{Vec3(0, 3, -5), 0.0f, Vec3(0, -1, 0), kInfinity};
    ASSERT_TRUE(es->intersect(toEquator, hit));
    const Vec2 uv = es->surface(toEquator, hit).uv;
    EXPECT_NEAR(std::min(uv.x, 1.0f - uv.x), 0.0f, 1e-5f) << "native " << useNative;
    EXPECT_NEAR(uv.y, 0.5f, 1e-5f) << "native " << useNative;
    // World +z side of the untextured ball: its uv would be (0.25, 0.5); none is computed.
    const Ray toPlain{Vec3(0, 0, 9), 0.0f, Vec3(0, 0, -1), kInfinity};
    ASSERT_TRUE(es->intersect(toPlain, hit));
    EXPECT_EQ(es->surface(toPlain, hit).uv, Vec2(0.0f)) << "native " << useNative;
  }
}

TEST(NativeSpheres, HitPointAndUvAreSurfacePointsBits) {
  Pcg32 rng(5, 1);
  auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * rng.nextFloat(); };
  int compared = 0;
  for (int i = 0; i < 100000; ++i) {
    const float scale = std::pow(10.0f, uniform(-3.0f, 5.0f));
    const Sphere s{Vec3(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)) * scale, uniform(0.1f, 2.0f) * scale};
    const Vec3 origin = s.center + Vec3(uniform(-4, 4), uniform(-4, 4), uniform(-4, 4)) * s.radius;
    const Vec3 aim = s.center + Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)) * s.radius;
    const Ray ray{origin, 0.0f, aim - origin, kInfinity};
    SolidSpan span;
    if (!intersectSpan(s, ray, span)) continue;
    ++compared;
    const SurfacePoint reference = surfacePoint(s, ray, span.enter);
    const SurfacePoint p = sphereHitPoint(s, ray, span.enter.t, span.enter.normal);
    ASSERT_TRUE(sameBits(p.p, reference.p)) << i;
    ASSERT_TRUE(sameBits(p.pError, reference.pError)) << i;
    ASSERT_TRUE(sameBits(p.normal, reference.normal)) << i;
    const Vec2 uv = sphereUv(p.normal);
    ASSERT_TRUE(sameBits(uv.x, reference.uv.x) && sameBits(uv.y, reference.uv.y)) << i;
  }
  EXPECT_GT(compared, 30000);
}

/// Rays leaving random points of a sphere, offset by the hit's error bound:
/// outwards they must miss the sphere, inwards they must reach its far side.
void expectCleanDepartures(const Sphere& object, const Transform& w, EmbreeBuildOptions options, std::size_t native,
                           const char* what) {
  Scene scene;
  addShape(scene, object, addDiffuse(scene, "white", Rgb(0.5f)), w);
  const auto es = buildOrDie(scene, options);
  ASSERT_TRUE(es);
  EXPECT_EQ(es->nativeSphereCount(), native) << what;
  const Vec3 centre = w.point(object.center);
  const float radius = glm::length(w.vector(Vec3(object.radius, 0, 0)));
  Pcg32 rng(17, 4);
  auto direction = [&] {
    const Vec3 d(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f);
    return glm::normalize(d);
  };
  int outwardHits = 0, inwardMisses = 0, inwardShort = 0, tested = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 from = centre + 3.0f * radius * direction();
    const Ray in{from, 0.0f, centre + 0.9f * radius * direction() - from, kInfinity};
    RayHit hit;
    if (!es->intersect(in, hit)) continue;
    const SurfaceHit s = es->surface(in, hit);
    Vec3 out = direction();
    if (glm::dot(out, s.ng) < 0.0f) out = -out;
    // Outwards: anything but the sphere (nothing else is in the scene).
    const Ray leave{offsetRayOrigin(s.p, s.pError, s.ng, out), 0.0f, out, kInfinity};
    RayHit again;
    outwardHits += es->intersect(leave, again) || es->occluded(leave) ? 1 : 0;
    // Inwards at more than ~6 degrees from the tangent plane: the chord is over a tenth of the radius.
    const Vec3 down = -out;
    if (glm::dot(down, -s.ng) > 0.1f) {
      const Ray enter{offsetRayOrigin(s.p, s.pError, s.ng, down), 0.0f, down, kInfinity};
      if (!es->intersect(enter, again)) ++inwardMisses;
      else if (again.t * glm::length(down) < 0.1f * radius) ++inwardShort;
    }
    ++tested;
  }
  EXPECT_GT(tested, 15000) << what;
  EXPECT_EQ(outwardHits, 0) << what << ": rays leaving the surface hit it again";
  EXPECT_EQ(inwardMisses, 0) << what << ": rays entering the solid found no far side";
  EXPECT_EQ(inwardShort, 0) << what << ": rays entering the solid hit their own origin";
}

TEST(NativeSpheres, DeparturesFromTheSurfaceAtExtremeScales) {
  for (const float scale : {1e-3f, 1.0f, 1e5f}) {
    const Vec3 offset = Vec3(1.3f, -2.9f, 0.7f) * (10.0f * scale);
    const Transform similarity = Transform::translate(offset) * Transform::rotate(radians(23), Vec3(1, -2, 1)) *
                                 Transform::scale(Vec3(scale));
    const std::string at = " at scale " + std::to_string(scale);
    expectCleanDepartures(Sphere{offset, scale}, {}, native(), 1, ("native" + at).c_str());
    expectCleanDepartures(Sphere{offset, scale}, {}, userGeometry(), 0, ("user geometry" + at).c_str());
    expectCleanDepartures(Sphere{Vec3(0), 1}, similarity, native(), 1, ("native, transformed" + at).c_str());
    expectCleanDepartures(Sphere{Vec3(0), 1}, similarity, userGeometry(), 0,
                          ("user geometry, transformed" + at).c_str());
  }
}

}  // namespace
}  // namespace penumbra::test
