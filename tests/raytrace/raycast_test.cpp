// The ray-casting integrator through the whole renderer, pixel by pixel
// against closed forms: a point light over a diffuse floor, emitters seen
// from the front and the back, misses.
#include <gtest/gtest.h>

#include "raytrace/renderer.h"
#include "raytrace/test_scenes.h"

namespace penumbra::test {
namespace {

RenderOptions quietOptions(const Scene& scene) {
  RenderOptions o;
  o.settings = scene.render;
  o.showProgress = false;
  return o;
}

Image renderOrDie(const Scene& scene, const RenderOptions& options) {
  Result<RenderOutput> out = render(scene, options);
  EXPECT_TRUE(out.ok()) << (out.ok() ? "" : out.error().message);
  return out.ok() ? out.value().image : Image();
}

TEST(Raycast, PointLightOverDiffuseFloorGivesTheAnalyticRadiance) {
  // Looking straight down from height 3 onto the floor y = 0; the light at
  // (1, 2, 0). A pinpoint box filter puts every sample at its pixel's centre.
  Scene scene;
  const float rho = 0.5f, intensity = 10.0f;
  addPolygon(scene, {{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}}, addDiffuse(scene, "floor", Rgb(rho)));
  scene.lights.points.push_back({Vec3(1, 2, 0), Rgb(intensity)});
  scene.camera = lookingAt(Vec3(0, 3, 0), Vec3(0), Vec3(0, 0, -1), 40.0f, 33, 33);
  scene.render.spp = 1;
  scene.render.filter = FilterKind::Box;
  scene.render.filterRadius = 1e-3f;
  const Image image = renderOrDie(scene, quietOptions(scene));
  ASSERT_EQ(image.width, 33);

  for (int px : {16, 24, 30, 5}) {
    // The pixel's centre ray: image x runs along world +x, the row through the middle stays at z = 0.
    const float sx = (2.0f * (float(px) + 0.5f) / 33.0f - 1.0f) * std::tan(radians(20.0f));
    const float x = 3.0f * sx;
    const float d2 = (1.0f - x) * (1.0f - x) + 4.0f;
    const float cosTheta = 2.0f / std::sqrt(d2);
    const float expected = rho / kPi * intensity * cosTheta / d2;
    EXPECT_NEAR(image.at(px, 16).x, expected, 2e-4f * expected) << "pixel " << px;
    EXPECT_EQ(image.at(px, 16).x, image.at(px, 16).z) << "grey in, grey out";
  }
}

TEST(Raycast, EmittersAreSeenFromTheFrontOnlyAndMissesAreBlack) {
  // Left: an emitter facing the camera. Right: one facing away. Top rows: nothing.
  Scene scene;
  const MaterialId lamp = addEmitter(scene, "lamp", Rgb(2.0f, 3.0f, 4.0f));
  addPolygon(scene, {{-2, -2, -2}, {0, -2, -2}, {0, 0.5f, -2}, {-2, 0.5f, -2}}, lamp);  // CCW from +z: faces the camera
  addPolygon(scene, {{0, -2, -2}, {0, 0.5f, -2}, {2, 0.5f, -2}, {2, -2, -2}}, lamp);   // CW from +z: faces away
  scene.camera = lookingAt(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 90.0f, 20, 20);
  scene.render.spp = 4;
  scene.render.filter = FilterKind::Box;
  scene.render.filterRadius = 0.5f;
  const Image image = renderOrDie(scene, quietOptions(scene));
  EXPECT_EQ(image.at(4, 15), Rgb(2.0f, 3.0f, 4.0f)) << "the front face shows L_e exactly";
  EXPECT_EQ(image.at(15, 15), Rgb(0.0f)) << "the back face does not emit";
  EXPECT_EQ(image.at(10, 1), Rgb(0.0f)) << "nothing there";
}

TEST(Raycast, AreaLightLightsTheFloorBelowIt) {
  // A small downward lamp over a floor: the floor under it is lit, the
  // lamp's back (seen from above) is dark, and all of it is finite.
  Scene scene;
  addPolygon(scene, {{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}}, addDiffuse(scene, "floor", Rgb(0.5f)));
  addPolygon(scene, {{-0.2f, 1, -0.2f}, {0.2f, 1, -0.2f}, {0.2f, 1, 0.2f}, {-0.2f, 1, 0.2f}},
             addEmitter(scene, "lamp", Rgb(20.0f)));
  scene.camera = lookingAt(Vec3(0, 3, 0), Vec3(0), Vec3(0, 0, -1), 60.0f, 32, 32);
  scene.render.spp = 4;
  scene.render.lightSamples = 4;
  RenderOptions options = quietOptions(scene);
  Result<RenderOutput> out = render(scene, options);
  ASSERT_TRUE(out.ok()) << out.error().message;
  const Image& image = out.value().image;
  EXPECT_EQ(image.at(16, 16), Rgb(0.0f)) << "the lamp's back hides the floor below";
  EXPECT_GT(image.at(16, 4).x, 0.0f) << "the floor beside the lamp is lit";
  for (const Rgb& p : image.pixels) ASSERT_TRUE(isFinite(p));
  EXPECT_GT(out.value().stats.number("rays.shadow"), 0.0);
}

}  // namespace
}  // namespace penumbra::test
