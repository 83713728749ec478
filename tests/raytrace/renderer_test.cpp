// The renderer's contracts: bit-identical images for any thread count, exact
// constant images for every filter, the figures it records, and errors
// instead of exceptions.
#include "raytrace/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "engine/setting_names.h"
#include "raytrace/integrator.h"
#include "raytrace/test_scenes.h"

namespace penumbra::test {
namespace {

/// A small Cornell-like room with every kind of geometry and light.
Scene roomScene() {
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.73f));
  const MaterialId red = addDiffuse(scene, "red", Rgb(0.63f, 0.06f, 0.05f));
  const MaterialId green = addDiffuse(scene, "green", Rgb(0.14f, 0.45f, 0.09f));
  Material plastic;
  plastic.diffuse = Rgb(0.2f, 0.2f, 0.6f);
  plastic.specular = Rgb(0.5f);
  plastic.shininess = 60.0f;
  const MaterialId blue = scene.addMaterial("plastic", plastic);
  const MaterialId lamp = addEmitter(scene, "lamp", Rgb(17, 12, 4));

  addPolygon(scene, {{0, 0, 0}, {0, 0, 5}, {5, 0, 5}, {5, 0, 0}}, white);      // floor, up
  addPolygon(scene, {{0, 5, 0}, {5, 5, 0}, {5, 5, 5}, {0, 5, 5}}, white);      // ceiling, down
  addPolygon(scene, {{0, 0, 0}, {5, 0, 0}, {5, 5, 0}, {0, 5, 0}}, white);      // back wall, +z
  addPolygon(scene, {{0, 0, 0}, {0, 5, 0}, {0, 5, 5}, {0, 0, 5}}, red);        // left, +x
  addPolygon(scene, {{5, 0, 0}, {5, 0, 5}, {5, 5, 5}, {5, 5, 0}}, green);      // right, -x
  addPolygon(scene, {{2, 4.99f, 2}, {3, 4.99f, 2}, {3, 4.99f, 3}, {2, 4.99f, 3}}, lamp);  // facing down
  addShape(scene, Sphere{Vec3(1.5f, 1, 2), 1}, blue);
  addShape(scene, Box{Vec3(-0.6f), Vec3(0.6f)}, white,
           Transform::translate(Vec3(3.5f, 0.6f, 3)) * Transform::rotate(radians(30), Vec3(0, 1, 0)));
  scene.meshes.push_back(unitSquareMesh());
  scene.meshInstances.push_back({0, Transform::translate(Vec3(2.5f, 2.5f, 0.01f)), white, "poster"});
  scene.meshInstances.push_back({0, Transform::translate(Vec3(1, 3.5f, 0.01f)) * Transform::scale(Vec3(0.5f)), red, "small"});
  scene.lights.points.push_back({Vec3(4, 4, 4), Rgb(3.0f)});
  scene.camera = lookingAt(Vec3(2.5f, 2.5f, 12), Vec3(2.5f, 2.5f, 0), Vec3(0, 1, 0), 30.0f, 70, 45);
  scene.render.spp = 4;
  scene.render.lightSamples = 2;
  scene.render.seed = 42;
  return scene;
}

RenderOptions options(const Scene& scene, int threads) {
  RenderOptions o;
  o.settings = scene.render;
  o.threads = threads;
  o.showProgress = false;
  return o;
}

TEST(Renderer, ImagesAreBitIdenticalForOneAndTwoThreads) {
  const Scene scene = roomScene();
  Result<RenderOutput> one = render(scene, options(scene, 1));
  Result<RenderOutput> two = render(scene, options(scene, 2));
  ASSERT_TRUE(one.ok()) << one.error().message;
  ASSERT_TRUE(two.ok()) << two.error().message;
  const Image& a = one.value().image;
  const Image& b = two.value().image;
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  for (std::size_t i = 0; i < a.pixels.size(); ++i) ASSERT_EQ(a.pixels[i], b.pixels[i]) << "pixel " << i;
  // And the picture is not trivially black: the red wall reads red.
  const Rgb left = a.at(6, 22);
  EXPECT_GT(left.x, 2.0f * left.y) << left.x << " " << left.y;
  EXPECT_EQ(one.value().stats.number("rays.total"), two.value().stats.number("rays.total"));
}

TEST(Renderer, EverySamplerIsBitIdenticalForOneAndTwoThreads) {
  for (const SamplerKind sampler : {SamplerKind::Independent, SamplerKind::Sobol}) {
    for (const char* integrator : {"path", "raycast", "whitted"}) {
      Scene scene = roomScene();
      scene.render.integrator = integrator;
      scene.render.sampler = sampler;
      scene.render.spp = 5;  // rounded up to 9: no power of two
      const Image a = render(scene, options(scene, 1)).value().image;
      const Image b = render(scene, options(scene, 2)).value().image;
      ASSERT_EQ(a.pixels.size(), b.pixels.size());
      for (std::size_t i = 0; i < a.pixels.size(); ++i)
        ASSERT_EQ(a.pixels[i], b.pixels[i]) << settingName(sampler) << " " << integrator << " pixel " << i;
    }
  }
}

/// The image's mean luminance.
double meanOf(const Image& image) {
  double sum = 0.0;
  for (const Rgb& p : image.pixels) sum += double(luminance(p));
  return sum / double(image.pixels.size());
}

TEST(Renderer, SamplersAgreeOnTheMeanWithinTheNoise) {
  // Every sampler estimates the same integral: the path-traced room's mean
  // luminance agrees within 5 standard errors of the difference. The noise
  // comes from two independent renders of other seeds: half the mean
  // squared difference of their pixels is a pixel's variance.
  Scene scene = roomScene();
  scene.render.integrator = "path";
  scene.render.spp = 64;
  scene.render.sampler = SamplerKind::Independent;
  scene.render.seed = 1001;
  const Image a = render(scene, options(scene, 2)).value().image;
  scene.render.seed = 1002;
  const Image b = render(scene, options(scene, 2)).value().image;
  double squared = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = double(luminance(a.pixels[i])) - double(luminance(b.pixels[i]));
    squared += d * d;
  }
  const double pixelVariance = squared / double(a.pixels.size()) / 2.0;
  const double meanError = std::sqrt(pixelVariance / double(a.pixels.size()));
  ASSERT_GT(meanError, 0.0);
  scene.render.seed = 42;
  std::vector<double> means;
  for (const SamplerKind sampler : {SamplerKind::Independent, SamplerKind::Stratified, SamplerKind::Sobol}) {
    scene.render.sampler = sampler;
    means.push_back(meanOf(render(scene, options(scene, 2)).value().image));
  }
  // The PCG samplers' noise bounds the difference; Sobol's is lower.
  const double bound = 5.0 * std::sqrt(2.0) * meanError;
  EXPECT_NEAR(means[0], means[1], bound);
  EXPECT_NEAR(means[0], means[2], bound);
  EXPECT_NEAR(means[1], means[2], bound);
  EXPECT_GT(means[2], 10.0 * bound) << "the room is lit";
}

// 65536 x 32768 pixels need about 90 GiB of film: refused before the scene is
// built, with the size and the way out, instead of "out of memory" later.
TEST(Renderer, FilmLargerThanMemoryIsRefusedBeforeWork) {
  Scene scene = roomScene();
  scene.camera = lookingAt(Vec3(2.5f, 2.5f, 12), Vec3(2.5f, 2.5f, 0), Vec3(0, 1, 0), 30.0f, 65536, 32768);
  const Result<RenderOutput> r = render(scene, options(scene, 1));
  ASSERT_FALSE(r.ok());
  const std::string& m = r.error().message;
  EXPECT_NE(m.find("the 65536 x 32768 image needs about"), std::string::npos) << m;
  EXPECT_NE(m.find("GiB"), std::string::npos) << m;
  EXPECT_NE(m.find("--crop"), std::string::npos) << m;
}

TEST(Renderer, DifferentSeedsGiveDifferentNoise) {
  Scene scene = roomScene();
  const Image a = render(scene, options(scene, 2)).value().image;
  scene.render.seed = 43;
  const Image b = render(scene, options(scene, 2)).value().image;
  int differing = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) differing += a.pixels[i] != b.pixels[i] ? 1 : 0;
  EXPECT_GT(differing, 100);
}

TEST(Renderer, ConstantRadianceImageIsExactlyConstantForEveryFilter) {
  // The camera faces a huge emitter that fills the whole view.
  Scene scene;
  const Rgb radiance(0.3f, 0.7f, 1.9f);
  addShape(scene, Sphere{Vec3(0, 0, -101), 100}, addEmitter(scene, "glow", radiance));
  scene.camera = lookingAt(Vec3(0), Vec3(0, 0, -1), Vec3(0, 1, 0), 30.0f, 24, 20);
  for (FilterKind kind : {FilterKind::Box, FilterKind::Tent, FilterKind::Gaussian, FilterKind::Mitchell}) {
    scene.render.filter = kind;
    scene.render.filterRadius = kind == FilterKind::Mitchell ? 2.0f : 1.5f;
    scene.render.spp = 9;
    const Image image = render(scene, options(scene, 2)).value().image;
    for (const Rgb& p : image.pixels) ASSERT_EQ(p, radiance) << "filter " << int(kind);
  }
}

TEST(Renderer, RecordsItsFigures) {
  Scene scene = roomScene();
  scene.render.spp = 3;  // rounded up to 4 = 2 x 2 strata
  Result<RenderOutput> out = render(scene, options(scene, 2));
  ASSERT_TRUE(out.ok()) << out.error().message;
  const Stats& s = out.value().stats;
  EXPECT_EQ(s.number("render.spp"), 4.0);
  EXPECT_EQ(s.number("rays.primary"), 70.0 * 45.0 * 4.0);
  EXPECT_GT(s.number("rays.shadow"), 0.0);
  EXPECT_EQ(s.number("rays.total"), s.number("rays.primary") + s.number("rays.shadow") + s.number("rays.secondary"));
  EXPECT_EQ(s.number("rays.invalid"), 0.0);
  EXPECT_EQ(s.number("scene.triangles"), 2.0 + 6 * 2.0);
  EXPECT_EQ(s.number("image.width"), 70.0);
  EXPECT_EQ(s.number("image.height"), 45.0);
  EXPECT_EQ(s.number("threads"), 2.0);
  EXPECT_GT(s.number("bvh.bytes"), 0.0);
  for (const char* key : {"bvh.build_seconds", "render.seconds", "rays.mrays_per_second"})
    EXPECT_NE(s.find(key), nullptr) << key;
}

TEST(Renderer, InvalidCameraRaysAreCountedAndBlack) {
  Scene scene = roomScene();
  scene.camera.eye.x = std::numeric_limits<float>::quiet_NaN();
  scene.render.spp = 1;
  Result<RenderOutput> out = render(scene, options(scene, 1));
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_EQ(out.value().stats.number("rays.invalid"), 70.0 * 45.0);
  for (const Rgb& p : out.value().image.pixels) ASSERT_EQ(p, Rgb(0.0f));
}

TEST(Renderer, UnknownIntegratorIsAnErrorListingTheKnownOnes) {
  Scene scene = roomScene();
  scene.render.integrator = "raycats";
  Result<RenderOutput> out = render(scene, options(scene, 1));
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().message.find("raycats"), std::string::npos) << out.error().message;
  EXPECT_NE(out.error().message.find("raycast"), std::string::npos) << out.error().message;
  EXPECT_FALSE(makeIntegrator("whitted?").ok());
  ASSERT_TRUE(makeIntegrator("raycast").ok());
  EXPECT_STREQ(makeIntegrator("raycast").value()->name(), "raycast");
}

TEST(Renderer, BadSettingsAreErrorsNotCrashes) {
  Scene scene = roomScene();
  RenderOptions o = options(scene, 1);
  o.settings.spp = 0;
  EXPECT_FALSE(render(scene, o).ok());
  o = options(scene, 1);
  o.settings.filterRadius = 0.0f;
  EXPECT_FALSE(render(scene, o).ok());
  scene.camera.width = 0;
  Result<RenderOutput> out = render(scene, options(scene, 1));
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().message.find("resolution"), std::string::npos) << out.error().message;
}

}  // namespace
}  // namespace penumbra::test
