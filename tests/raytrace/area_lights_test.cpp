// Area-light sampling: Monte Carlo irradiance estimates from the samples'
// densities against closed forms (Lambert's polygon formula, a sphere's
// cap), front faces only, and selection in proportion to power.
#include "raytrace/area_lights.h"

#include <gtest/gtest.h>

#include <cstring>

#include "engine/rng.h"
#include "raytrace/embree_scene.h"
#include "raytrace/lambert.h"
#include "raytrace/test_scenes.h"

namespace penumbra::test {
namespace {

/// The estimate of irradiance at x (normal n): mean of L cos / pdf over n^2 stratified samples.
double estimateIrradiance(const AreaLights& lights, Vec3 x, Vec3 n, int side = 256) {
  Pcg32 rng(11, 5);
  double sum = 0.0;
  for (int i = 0; i < side * side; ++i) {
    const Vec2 u((float(i % side) + rng.nextFloat()) / float(side), (float(i / side) + rng.nextFloat()) / float(side));
    AreaLightSample s;
    if (!lights.sample(x, rng.nextFloat(), u, s)) continue;
    const float cosTheta = glm::dot(n, glm::normalize(s.p - x));
    if (cosTheta > 0.0f) sum += double(s.radiance.x) * cosTheta / s.pdf;
  }
  return sum / double(side * side);
}

// The square x, z in [-0.5, 0.5] at height 2, facing down.
const std::vector<Vec3> kCeilingLight = {{-0.5f, 2, -0.5f}, {0.5f, 2, -0.5f}, {0.5f, 2, 0.5f}, {-0.5f, 2, 0.5f}};

TEST(AreaLights, PolygonEmitterGivesLambertsIrradiance) {
  Scene scene;
  addPolygon(scene, kCeilingLight, addEmitter(scene, "lamp", Rgb(5.0f)));
  const AreaLights lights = AreaLights::build(scene);
  EXPECT_EQ(lights.size(), 2u) << "one emitter per triangle";
  EXPECT_NEAR(lights.totalPower().x, kPi * 5.0f, 1e-4f);
  for (Vec3 x : {Vec3(0), Vec3(0.3f, 0, 0.1f), Vec3(2, 0.5f, -1)}) {
    const double expected = lambertIrradiance(kCeilingLight, x, Vec3(0, 1, 0), 5.0);
    EXPECT_NEAR(estimateIrradiance(lights, x, Vec3(0, 1, 0)), expected, 0.01 * expected) << x.x;
  }
}

TEST(AreaLights, SamplesLieOnTheEmitterWithItsFrontNormal) {
  Scene scene;
  addPolygon(scene, kCeilingLight, addEmitter(scene, "lamp", Rgb(1, 2, 3)));
  const AreaLights lights = AreaLights::build(scene);
  Pcg32 rng(3, 3);
  for (int i = 0; i < 1000; ++i) {
    AreaLightSample s;
    ASSERT_TRUE(lights.sample(Vec3(0.1f, 0, 0.2f), rng.nextFloat(), Vec2(rng.nextFloat(), rng.nextFloat()), s));
    EXPECT_NEAR(s.p.y, 2.0f, 1e-6f);
    EXPECT_LE(std::fabs(s.p.x), 0.5f + 1e-6f);
    EXPECT_LE(std::fabs(s.p.z), 0.5f + 1e-6f);
    EXPECT_EQ(s.n, Vec3(0, -1, 0));
    EXPECT_EQ(s.radiance, Rgb(1, 2, 3));
  }
}

TEST(AreaLights, NothingLeavesTheBackOfAPolygon) {
  Scene scene;
  addPolygon(scene, kCeilingLight, addEmitter(scene, "lamp", Rgb(5.0f)));
  const AreaLights lights = AreaLights::build(scene);
  Pcg32 rng(1, 1);
  for (int i = 0; i < 100; ++i) {
    AreaLightSample s;
    EXPECT_FALSE(lights.sample(Vec3(0, 3, 0), rng.nextFloat(), Vec2(rng.nextFloat(), rng.nextFloat()), s));
  }
}

TEST(AreaLights, InstancedMeshEmitterUsesItsWorldPlacement) {
  // The unit square turned to face down (+z to -y), doubled, lifted to y = 2.
  Scene scene;
  scene.meshes.push_back(unitSquareMesh());
  scene.meshInstances.push_back({0,
                                 Transform::translate(Vec3(0, 2, 0)) * Transform::rotate(radians(90), Vec3(1, 0, 0)) *
                                     Transform::scale(Vec3(2)),
                                 addEmitter(scene, "lamp", Rgb(2.0f)), "lamp"});
  const AreaLights lights = AreaLights::build(scene);
  const std::vector<Vec3> square = {{-1, 2, -1}, {1, 2, -1}, {1, 2, 1}, {-1, 2, 1}};
  const Vec3 x(0.4f, 0, -0.3f);
  const double expected = lambertIrradiance(square, x, Vec3(0, 1, 0), 2.0);
  EXPECT_NEAR(estimateIrradiance(lights, x, Vec3(0, 1, 0)), expected, 0.01 * expected);
  EXPECT_NEAR(lights.totalPower().x, kPi * 2.0f * 4.0f, 1e-3f);
}

TEST(AreaLights, SphereEmitterGivesItsCapIrradiance) {
  // A sphere of radius R at distance d straight above: E = pi L (R / d)^2.
  for (const Transform& w : {Transform{}, Transform::translate(Vec3(0, 3, 0)) * Transform::scale(Vec3(0.5f))}) {
    Scene scene;
    const Shape sphere = w.isIdentity() ? Shape(Sphere{Vec3(0, 3, 0), 0.5f}) : Shape(Sphere{Vec3(0), 1.0f});
    addShape(scene, sphere, addEmitter(scene, "lamp", Rgb(4.0f)), w);
    const AreaLights lights = AreaLights::build(scene);
    ASSERT_EQ(lights.size(), 1u);
    const double expected = kPi * 4.0 * (0.5 / 3.0) * (0.5 / 3.0);
    EXPECT_NEAR(estimateIrradiance(lights, Vec3(0), Vec3(0, 1, 0)), expected, 0.01 * expected);
    EXPECT_NEAR(lights.totalPower().x, kPi * 4.0f * 4.0f * kPi * 0.25f, 1e-3f);
  }
}

TEST(AreaLights, BoxEmitsFromTheFaceThatSeesThePoint) {
  // Below a unit cube only its bottom face is visible; its samples alone count.
  Scene scene;
  addShape(scene, Box{Vec3(-0.5f, 1, -0.5f), Vec3(0.5f, 2, 0.5f)}, addEmitter(scene, "lamp", Rgb(3.0f)));
  const AreaLights lights = AreaLights::build(scene);
  const std::vector<Vec3> bottom = {{-0.5f, 1, -0.5f}, {0.5f, 1, -0.5f}, {0.5f, 1, 0.5f}, {-0.5f, 1, 0.5f}};
  const Vec3 x(0.2f, 0, 0.1f);
  const double expected = lambertIrradiance(bottom, x, Vec3(0, 1, 0), 3.0);
  EXPECT_NEAR(estimateIrradiance(lights, x, Vec3(0, 1, 0)), expected, 0.015 * expected);
}

TEST(AreaLights, EmittersAreChosenInProportionToPower) {
  Scene scene;
  addPolygon(scene, {{0, 2, 0}, {1, 2, 0}, {1, 2, 1}, {0, 2, 1}}, addEmitter(scene, "dim", Rgb(1.0f)));
  addPolygon(scene, {{-1, 2, 0}, {0, 2, 0}, {0, 2, 1}, {-1, 2, 1}}, addEmitter(scene, "bright", Rgb(3.0f)));
  addPolygon(scene, {{5, 2, 5}, {6, 2, 5}, {6, 2, 6}, {5, 2, 6}}, addDiffuse(scene, "not a light", Rgb(0.5f)));
  const AreaLights lights = AreaLights::build(scene);
  ASSERT_EQ(lights.size(), 4u);
  int bright = 0, n = 20000;
  for (int i = 0; i < n; ++i) {
    AreaLightSample s;
    ASSERT_TRUE(lights.sample(Vec3(0, 0, 0.5f), (float(i) + 0.5f) / float(n), Vec2(0.3f, 0.3f), s));
    bright += s.emitter >= 2 ? 1 : 0;
  }
  EXPECT_NEAR(double(bright) / n, 0.75, 0.001);
}

TEST(AreaLights, SceneWithoutEmittersHasNoLights) {
  Scene scene;
  addShape(scene, Sphere{Vec3(0), 1}, addDiffuse(scene, "white", Rgb(0.5f)));
  addShape(scene, Plane{Vec3(0, 1, 0), 0}, addEmitter(scene, "glowing floor", Rgb(1.0f)));  // unsampleable
  const AreaLights lights = AreaLights::build(scene);
  EXPECT_TRUE(lights.empty());
  AreaLightSample s;
  EXPECT_FALSE(lights.sample(Vec3(0, 2, 0), 0.5f, Vec2(0.5f), s));
}

/// AreaLights::sample must give what the sampling shared with the GPU
/// renderer gives, bit for bit.
TEST(AreaLights, SamplesAreTheSharedSamplersBits) {
  Scene scene;
  addPolygon(scene, kCeilingLight, addEmitter(scene, "lamp", Rgb(5.0f, 4.0f, 3.0f)));
  addPolygon(scene, {{-1, 1, 3}, {1, 1, 3}, {0, 2.5f, 3.5f}}, addEmitter(scene, "slanted", Rgb(2.0f)));
  addShape(scene, Sphere{Vec3(3, 1, 0), 0.5f}, addEmitter(scene, "ball", Rgb(1.0f)),
           Transform::translate(Vec3(0, 1, 0)) * Transform::scale(Vec3(1, 2, 1)));
  const AreaLights lights = AreaLights::build(scene);
  const AreaEmitterSet set = gatherAreaEmitters(scene);
  const auto shapeAt = [&](std::uint32_t i) {
    const ShapeInstance& s = scene.shapes[i];
    return EmitterShape{&s.shape, &s.worldFromObject, s.worldFromObject.isIdentity()};
  };
  auto bits = [](const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; };
  Pcg32 rng(23, 2);
  int sampled = 0;
  for (int i = 0; i < 200000; ++i) {
    const Vec3 ref(4.0f * rng.nextFloat() - 2.0f, 3.0f * rng.nextFloat() - 1.0f, 4.0f * rng.nextFloat() - 2.0f);
    const float uSelect = rng.nextFloat();
    const Vec2 u(rng.nextFloat(), rng.nextFloat());
    AreaLightSample a{}, b{};
    const bool ok = lights.sample(ref, uSelect, u, a);
    ASSERT_EQ(ok, sampleAreaEmitters(set.view(), shapeAt, ref, uSelect, u, b)) << i;
    if (!ok) continue;
    ++sampled;
    ASSERT_TRUE(bits(&a.p, &b.p, sizeof a.p) && bits(&a.n, &b.n, sizeof a.n)) << i;
    ASSERT_TRUE(bits(&a.radiance, &b.radiance, sizeof a.radiance) && bits(&a.pdf, &b.pdf, sizeof a.pdf)) << i;
    ASSERT_EQ(a.emitter, b.emitter) << i;
  }
  EXPECT_GT(sampled, 50000);
}

/// The density pdf() gives the hit that a ray towards a sample finds, over
/// the sample's own: MIS weighs the two strategies with these.
void expectPdfOfHitsMatchesSamples(const Scene& scene, const Vec3& ref, int samples, int& compared) {
  const AreaLights lights = AreaLights::build(scene);
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  ASSERT_TRUE(embree.ok());
  Pcg32 rng(7, 1);
  for (int i = 0; i < samples; ++i) {
    AreaLightSample s;
    if (!lights.sample(ref, rng.nextFloat(), Vec2(rng.nextFloat(), rng.nextFloat()), s)) continue;
    const Ray ray{ref, 0.0f, s.p - ref, 1.0001f};
    RayHit hit;
    ASSERT_TRUE(embree.value()->intersect(ray, hit));
    const SurfaceHit h = embree.value()->surface(ray, hit);
    if (glm::length(h.p - s.p) > 1e-4f * glm::length(s.p - ref)) continue;  // another emitter (or a box edge) in the way
    // Near a silhouette the density is 1 / cos of a grazing angle, and the
    // hit's float normal moves it by more than the tolerance.
    if (glm::dot(s.n, glm::normalize(ref - s.p)) < 0.2f) continue;
    EXPECT_NEAR(lights.pdf(h, ref), s.pdf, 2e-3f * s.pdf) << "sample " << i << " of emitter " << s.emitter;
    ++compared;
  }
}

TEST(AreaLights, PdfOfAHitOnAnEmitterIsTheDensityItWasSampledWith) {
  Scene scene;
  addPolygon(scene, kCeilingLight, addEmitter(scene, "lamp", Rgb(5.0f)));
  addShape(scene, Sphere{Vec3(2, 1.5f, 0), 0.3f}, addEmitter(scene, "ball", Rgb(1, 8, 2)));
  // An ellipsoid: the density divides by the transform's local area scale.
  addShape(scene, Sphere{Vec3(0), 1.0f}, addEmitter(scene, "egg", Rgb(3.0f)),
           Transform::translate(Vec3(-2, 1.5f, 0.5f)) * Transform::scale(Vec3(0.2f, 0.6f, 0.35f)));
  addShape(scene, Box{Vec3(0.5f, 3, 1), Vec3(1, 3.5f, 2)}, addEmitter(scene, "box", Rgb(2.0f)));
  int compared = 0;
  for (const Vec3& ref : {Vec3(0), Vec3(0.3f, -1, 2), Vec3(-4, 0.5f, -1)}) expectPdfOfHitsMatchesSamples(scene, ref, 400, compared);
  EXPECT_GT(compared, 600);
}

TEST(AreaLights, PdfIsZeroOffTheEmitters) {
  Scene scene;
  addPolygon(scene, kCeilingLight, addEmitter(scene, "lamp", Rgb(5.0f)));
  addPolygon(scene, {{-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}}, addDiffuse(scene, "floor", Rgb(0.5f)));
  const AreaLights lights = AreaLights::build(scene);
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  ASSERT_TRUE(embree.ok());
  const Ray down{Vec3(1.5f, 1, 0), 0.0f, Vec3(0, -1, 0), kInfinity};
  RayHit hit;
  ASSERT_TRUE(embree.value()->intersect(down, hit));
  EXPECT_EQ(lights.pdf(embree.value()->surface(down, hit), down.origin), 0.0f);
}

}  // namespace
}  // namespace penumbra::test
