// Direct lighting at chosen points against closed forms: point, spot and
// directional lights on a Lambertian surface, the Phong lobe on its mirror
// direction, and an area light's hard umbra, soft penumbra and full light.
#include "raytrace/direct_lighting.h"

#include <gtest/gtest.h>

#include "raytrace/area_lights.h"
#include "raytrace/lambert.h"
#include "raytrace/test_scenes.h"

namespace penumbra::test {
namespace {

/// A scene and everything addDirectLighting16 reads.
struct Bench {
  Scene scene;
  std::unique_ptr<EmbreeScene> embree;
  AreaLights lights;
  RenderContext context{};

  void build(int lightSamples = 1) {
    Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
    ASSERT_TRUE(built.ok()) << built.error().message;
    embree = std::move(built).value();
    lights = AreaLights::build(scene);
    context.scene = &scene;
    context.embree = embree.get();
    context.areaLights = &lights;
    context.settings.lightSamples = lightSamples;
    context.samplesPerPixel = 1;
  }

  /// The radiance towards `wo` from a floor point, averaged over `rounds` x 16 lanes.
  Rgb shade(Vec3 p, const Material& m, Vec3 wo = Vec3(0, 1, 0), int rounds = 1, RayCounters* counters = nullptr) {
    ShadingPoint points[16];
    bool active[16];
    Pcg32 rngs[16];
    Rgb sum(0.0f);
    RayCounters local;
    for (int r = 0; r < rounds; ++r) {
      Rgb radiance[16];
      for (int i = 0; i < 16; ++i) {
        points[i] = {p, Vec3(1e-6f), Vec3(0, 1, 0), Vec3(0, 1, 0), glm::normalize(wo), &m};
        active[i] = true;
        rngs[i] = Pcg32(std::uint64_t(r), std::uint64_t(i));
        radiance[i] = Rgb(0.0f);
      }
      addDirectLighting16(context, points, active, rngs, radiance, local);
      for (const Rgb& l : radiance) sum += l;
    }
    if (counters) *counters = local;
    return sum / float(16 * rounds);
  }
};

Material diffuse(float rho) {
  Material m;
  m.diffuse = Rgb(rho);
  return m;
}

TEST(DirectLighting, PointLightGivesInverseSquareCosineIrradiance) {
  Bench b;
  b.scene.lights.points.push_back({Vec3(1, 2, 0), Rgb(10.0f)});
  b.build();
  // d^2 = 5, cos = 2 / sqrt 5.
  const Rgb l = b.shade(Vec3(0), diffuse(0.5f));
  EXPECT_NEAR(l.x, 0.5f / kPi * 10.0f * (2.0f / std::sqrt(5.0f)) / 5.0f, 1e-6f);
}

TEST(DirectLighting, LightBelowTheSurfaceGivesNothing) {
  Bench b;
  b.scene.lights.points.push_back({Vec3(1, -2, 0), Rgb(10.0f)});
  b.scene.lights.directionals.push_back({Vec3(0, 1, 0), Rgb(3.0f)});  // travelling up, from below
  b.build();
  RayCounters rays;
  EXPECT_EQ(b.shade(Vec3(0), diffuse(0.5f), Vec3(0, 1, 0), 1, &rays), Rgb(0.0f));
  EXPECT_EQ(rays.shadow, 0u) << "no shadow ray for light that could not arrive";
}

TEST(DirectLighting, SpotLightFallsOffSmoothlyToItsCutoff) {
  // Straight down from (0, 2, 0); the floor point x is seen at angle atan(x / 2) off the axis.
  const float cosStart = std::cos(radians(20)), cosCutoff = std::cos(radians(40));
  for (float degrees : {10.0f, 30.0f, 45.0f}) {
    Bench b;
    b.scene.lights.spots.push_back({Vec3(0, 2, 0), Vec3(0, -1, 0), Rgb(8.0f), cosCutoff, cosStart});
    b.build();
    const float x = 2.0f * std::tan(radians(degrees));
    const float c = std::cos(radians(degrees));
    float falloff = 1.0f;
    if (degrees > 40) falloff = 0.0f;
    else if (degrees > 20) {
      const float t = (c - cosCutoff) / (cosStart - cosCutoff);
      falloff = t * t * (3 - 2 * t);
    }
    const float d2 = 4.0f + x * x;
    const Rgb l = b.shade(Vec3(x, 0, 0), diffuse(1.0f));
    EXPECT_NEAR(l.x, kInvPi * 8.0f * falloff * c / d2, 1e-6f) << degrees << " degrees";
  }
}

TEST(DirectLighting, DirectionalLightGivesIrradianceTimesCosine) {
  Bench b;
  b.scene.lights.directionals.push_back({glm::normalize(Vec3(1, -1, 0)), Rgb(2.0f)});
  b.build();
  EXPECT_NEAR(b.shade(Vec3(0), diffuse(0.6f)).x, 0.6f * kInvPi * 2.0f * std::sqrt(0.5f), 1e-6f);
}

TEST(DirectLighting, PhongPeakOnTheMirrorDirection) {
  // Viewer along (-1, 1, 0), light along (1, 1, 0): cos(alpha) = 1, cos(theta) = 1 / sqrt 2.
  Bench b;
  b.scene.lights.points.push_back({Vec3(3, 3, 0), Rgb(9.0f)});
  b.build();
  Material m;
  m.specular = Rgb(0.5f);
  m.shininess = 40.0f;
  const Rgb l = b.shade(Vec3(0), m, Vec3(-1, 1, 0));
  EXPECT_NEAR(l.x, 0.5f * 42.0f / (2.0f * kPi) * std::sqrt(0.5f) * 9.0f / 18.0f, 1e-5f);
  // Off the mirror direction the lobe drops as cos^n: the viewer straight up is 45 degrees away.
  const Rgb off = b.shade(Vec3(0), m, Vec3(0, 1, 0));
  EXPECT_NEAR(off.x, 0.5f * 42.0f / (2.0f * kPi) * std::pow(std::sqrt(0.5f), 40.0f) * std::sqrt(0.5f) * 9.0f / 18.0f,
              1e-9f);
}

TEST(DirectLighting, PointLightShadowIsHard) {
  Bench b;
  b.scene.lights.points.push_back({Vec3(0, 2, 0), Rgb(10.0f)});
  addPolygon(b.scene, {{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}}, addDiffuse(b.scene, "floor", Rgb(0.5f)));
  addShape(b.scene, Sphere{Vec3(0, 1, 0), 0.2f}, addDiffuse(b.scene, "ball", Rgb(0.5f)));
  b.build();
  EXPECT_EQ(b.shade(Vec3(0), diffuse(0.5f)), Rgb(0.0f));
  // Beyond the shadow the floor is lit: the floor itself does not shadow its own points.
  EXPECT_NEAR(b.shade(Vec3(1, 0, 0), diffuse(0.5f)).x, 0.5f / kPi * 10.0f * (2.0f / std::sqrt(5.0f)) / 5.0f, 1e-6f);
}

TEST(DirectLighting, AreaLightCastsUmbraPenumbraAndFullLight) {
  // A 1 x 1 light at height 2 facing down, a 0.6 x 0.6 black occluder at
  // height 1, the floor at 0. Under the centre the occluder hides the whole
  // light; at x = 0.5 it hides the part with x < 0.1; at x = 1.5 nothing.
  Bench b;
  const std::vector<Vec3> light = {{-0.5f, 2, -0.5f}, {0.5f, 2, -0.5f}, {0.5f, 2, 0.5f}, {-0.5f, 2, 0.5f}};
  addPolygon(b.scene, light, addEmitter(b.scene, "lamp", Rgb(10.0f)));
  addPolygon(b.scene, {{-0.3f, 1, -0.3f}, {-0.3f, 1, 0.3f}, {0.3f, 1, 0.3f}, {0.3f, 1, -0.3f}},
             addDiffuse(b.scene, "black", Rgb(0.0f)));
  addPolygon(b.scene, {{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}}, addDiffuse(b.scene, "floor", Rgb(0.5f)));
  b.build(64);
  const Material floor = diffuse(0.5f);

  RayCounters rays;
  EXPECT_EQ(b.shade(Vec3(0), floor, Vec3(0, 1, 0), 4, &rays), Rgb(0.0f)) << "umbra";
  EXPECT_EQ(rays.shadow, 4u * 16u * 64u) << "lightSamples shadow rays per point";

  const double full = 0.5 / kPi * lambertIrradiance(light, Vec3(1.5f, 0, 0), Vec3(0, 1, 0), 10.0);
  EXPECT_NEAR(b.shade(Vec3(1.5f, 0, 0), floor, Vec3(0, 1, 0), 8).x, full, 0.02 * full) << "full light";

  const double unoccluded = 0.5 / kPi * lambertIrradiance(light, Vec3(0.5f, 0, 0), Vec3(0, 1, 0), 10.0);
  // The visible strip x in (0.1, 0.5) of the light, by Lambert's formula too.
  const std::vector<Vec3> strip = {{0.1f, 2, -0.5f}, {0.5f, 2, -0.5f}, {0.5f, 2, 0.5f}, {0.1f, 2, 0.5f}};
  const double partial = 0.5 / kPi * lambertIrradiance(strip, Vec3(0.5f, 0, 0), Vec3(0, 1, 0), 10.0);
  const float penumbra = b.shade(Vec3(0.5f, 0, 0), floor, Vec3(0, 1, 0), 8).x;
  EXPECT_GT(penumbra, 0.1 * unoccluded);
  EXPECT_LT(penumbra, 0.9 * unoccluded);
  EXPECT_NEAR(penumbra, partial, 0.03 * partial);
}

}  // namespace
}  // namespace penumbra::test
