// The wavefront renderer's stages run by the host backend: closed-form
// images, the refusals, and the shipped scenes against raytrace's render().
// No GPU needed; the device backend runs the same stage functions.
#include <gtest/gtest.h>

#include "cuda/device.h"
#include "cuda/wavefront.h"
#include "wavefront_reference.h"
#include "wavefront_stops.h"

namespace penumbra::cuda {
namespace {

GpuRenderOptions hostBackend() {
  GpuRenderOptions o;
  o.backend = GpuBackend::Host;
  return o;
}

/// A camera on +z looking at a quad in z = 0 that fills its view.
Scene facingQuad(const Material& quadMaterial) {
  Scene scene;
  scene.camera.eye = Vec3(0.0f, 0.0f, 5.0f);
  scene.camera.lookAt = Vec3(0.0f);
  scene.camera.fovY = radians(40.0f);
  scene.camera.width = 16;
  scene.camera.height = 12;
  const MaterialId id = scene.addMaterial("quad", quadMaterial);
  scene.polygons.push_back({{Vec3(-10, -10, 0), Vec3(10, -10, 0), Vec3(10, 10, 0), Vec3(-10, 10, 0)}, id, "quad"});
  return scene;
}

void expectUniform(const Image& image, float expected) {
  ASSERT_FALSE(image.pixels.empty());
  for (const Rgb& p : image.pixels)
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(p[c], expected, 2e-6f * expected) << "channel " << c;
}

TEST(WavefrontHost, LambertQuadUnderDirectionalLightIsRhoOverPiTimesE) {
  Material white;
  white.diffuse = Rgb(0.5f);
  Scene scene = facingQuad(white);
  scene.lights.directionals.push_back({Vec3(0, 0, -1), Rgb(2.0f)});
  for (const char* integrator : {"raycast", "whitted"}) {
    RenderSettings settings;
    settings.integrator = integrator;
    settings.spp = 4;
    const Result<GpuRenderOutput> out = renderOnGpu(scene, settings, hostBackend());
    ASSERT_TRUE(out.ok()) << out.error().message;
    expectUniform(out.value().image, 0.5f / kPi * 2.0f);  // L = rho / pi * E cos 0
    EXPECT_EQ(out.value().stats.number("rays.primary"), 16 * 12 * 4);
    EXPECT_EQ(out.value().stats.number("rays.shadow"), 16 * 12 * 4);
  }
}

TEST(WavefrontHost, MirrorShowsTheEmitterBehindTheCameraTimesItsReflectance) {
  Material mirror;
  mirror.mirror = Rgb(0.5f);
  Scene scene = facingQuad(mirror);
  Material lamp;
  lamp.emission = Rgb(3.0f);
  const MaterialId id = scene.addMaterial("lamp", lamp);
  // Behind the camera, its front (counter-clockwise side) towards -z.
  scene.polygons.push_back(
      {{Vec3(-100, -100, 10), Vec3(-100, 100, 10), Vec3(100, 100, 10), Vec3(100, -100, 10)}, id, "lamp"});
  RenderSettings settings;
  settings.integrator = "whitted";
  settings.spp = 1;
  const Result<GpuRenderOutput> out = renderOnGpu(scene, settings, hostBackend());
  ASSERT_TRUE(out.ok()) << out.error().message;
  expectUniform(out.value().image, 0.5f * 3.0f);
  EXPECT_EQ(out.value().stats.number("rays.secondary"), 16 * 12);
}

TEST(WavefrontHost, RefusesCsgTexturesAndOtherIntegrators) {
  RenderSettings settings;
  Scene csg = loadTestScene("csg.json", 16, 1, settings);
  settings.integrator = "whitted";  // the scene names hybrid, which the GPU does not render
  Result<GpuRenderOutput> out = renderOnGpu(csg, settings, hostBackend());
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().message.find("CSG"), std::string::npos) << out.error().message;
  EXPECT_NE(out.error().message.find("--device cpu"), std::string::npos) << out.error().message;

  Scene box = loadTestScene("cornell-box.json", 16, 1, settings);
  settings.integrator = "path";
  out = renderOnGpu(box, settings, hostBackend());
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().message.find("raycast and whitted"), std::string::npos) << out.error().message;

  settings.integrator = "raycast";
  box.materials[0].diffuseTexture = 0;
  out = renderOnGpu(box, settings, hostBackend());
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().message.find("texture"), std::string::npos) << out.error().message;
}

TEST(WavefrontHost, DeviceBackendWithoutADeviceIsOneClearError) {
  if (deviceCount() > 0) GTEST_SKIP() << "a device is present: " << deviceDescription(0);
  RenderSettings settings;
  const Scene box = loadTestScene("cornell-box.json", 16, 1, settings);
  const Result<GpuRenderOutput> out = renderOnGpu(box, settings, GpuRenderOptions{});
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().message.find("--device cpu"), std::string::npos) << out.error().message;
}

struct SceneCase {
  const char* file;
  const char* integrator;  // nullptr: the scene's own
  int width;
  int spp;
  float adaptive = 0.0f;
  FilterKind filter = FilterKind::Gaussian;
};

void expectMatchesCpu(const SceneCase& c) {
  RenderSettings settings;
  const Scene scene = loadTestScene(c.file, c.width, c.spp, settings);
  if (c.integrator) settings.integrator = c.integrator;
  settings.adaptiveThreshold = c.adaptive;
  settings.filter = c.filter;
  const Image cpu = renderOnCpu(scene, settings);
  const Result<GpuRenderOutput> host = renderOnGpu(scene, settings, hostBackend());
  ASSERT_TRUE(host.ok()) << host.error().message;
  const Image& image = host.value().image;
  ASSERT_EQ(image.width, cpu.width);
  ASSERT_EQ(image.height, cpu.height);
  const double db = psnr(cpu, image);
  const std::size_t differing = differingPixels(cpu, image, 1e-3);
  EXPECT_GE(db, 40.0) << c.file << " " << settings.integrator;
  // The same random numbers in the same order make the images agree pixel by
  // pixel up to float rounding; 40 dB alone would let a shifted random
  // stream through (soft shadows of other samples, ~45-50 dB here).
  EXPECT_LE(differing, image.pixels.size() / 100) << c.file << " " << settings.integrator;
  if (c.adaptive > 0.0f) {
    EXPECT_GT(host.value().stats.number("render.adaptive_pixels"), 0.0);
  }
  std::printf("[ host backend vs CPU ] %s %s %dx%d %d spp: PSNR %.1f dB, %zu of %zu pixels differ by > 1e-3\n",
              c.file, settings.integrator.c_str(), image.width, image.height, c.spp, db, differing,
              image.pixels.size());
}

TEST(WavefrontHost, WhittedSceneMatchesCpu) { expectMatchesCpu({"whitted.json", "whitted", 96, 4}); }
// Mirrors, glass and a checkerboard under an integrator that follows no
// reflection (the GPU's raycast shaded the checkerboard's first colour only:
// 28 dB in the device run's CLI comparison).
TEST(WavefrontHost, WhittedSceneRaycastMatchesCpu) { expectMatchesCpu({"whitted.json", "raycast", 96, 4}); }
TEST(WavefrontHost, CornellGlassRaycastMatchesCpu) { expectMatchesCpu({"cornell-glass.json", "raycast", 96, 4}); }
TEST(WavefrontHost, CornellBoxRaycastMatchesCpu) { expectMatchesCpu({"cornell-box.json", "raycast", 64, 4}); }
TEST(WavefrontHost, CornellBoxWhittedMatchesCpu) { expectMatchesCpu({"cornell-box.json", "whitted", 64, 4}); }
TEST(WavefrontHost, CornellGlassMatchesCpu) { expectMatchesCpu({"cornell-glass.json", "whitted", 96, 4}); }
TEST(WavefrontHost, AdaptiveWhittedMatchesCpu) { expectMatchesCpu({"whitted.json", "whitted", 64, 4, 0.1f}); }
TEST(WavefrontHost, MitchellAndBoxFiltersMatchCpu) {
  expectMatchesCpu({"cornell-box.json", "raycast", 48, 4, 0.0f, FilterKind::Mitchell});
  expectMatchesCpu({"cornell-glass.json", "whitted", 48, 4, 0.0f, FilterKind::Box});
}

}  // namespace
}  // namespace penumbra::cuda

namespace penumbra::cuda {
namespace {

// The multi-GPU split shares row bands out to workers; on the host
// backend each worker is a thread. The image must not depend on how many.
TEST(WavefrontHost, RowBandsOverSeveralWorkersGiveTheImageOfOne) {
  RenderSettings settings;
  const Scene scene = loadTestScene("cornell-glass.json", 48, 2, settings);
  settings.integrator = "whitted";  // the scene names hybrid, which the GPU does not render
  settings.adaptiveThreshold = 0.1f;
  const Result<GpuRenderOutput> one = renderOnGpu(scene, settings, hostBackend());
  GpuRenderOptions three = hostBackend();
  three.gpus = 3;  // 12 bands of 4 rows over 3 threads
  const Result<GpuRenderOutput> split = renderOnGpu(scene, settings, three);
  ASSERT_TRUE(one.ok() && split.ok());
  EXPECT_EQ(split.value().stats.number("gpu.count"), 3);
  EXPECT_EQ(one.value().image.pixels, split.value().image.pixels);
  for (const char* kind : {"rays.primary", "rays.shadow", "rays.secondary"})
    EXPECT_EQ(one.value().stats.number(kind), split.value().stats.number(kind)) << kind;
}

}  // namespace
}  // namespace penumbra::cuda

namespace penumbra::cuda {
namespace {

// Stopping between waves, progress and the AOV layers (tests/cuda/wavefront_stops.h);
// the device runs the same checks in wavefront_test.cpp.
TEST(WavefrontHost, ProgressRisesToOne) { expectProgressReachesOne(hostBackend(), 0.0f); }
TEST(WavefrontHost, ProgressOfAdaptiveSamplingRisesToOne) { expectProgressReachesOne(hostBackend(), 0.1f); }
TEST(WavefrontHost, CancelAfterOnePassEqualsOnePass) { expectCancelAfterPassesEqualsThosePasses(hostBackend(), 1); }
TEST(WavefrontHost, CancelAfterThreePassesEqualsThreePasses) {
  expectCancelAfterPassesEqualsThosePasses(hostBackend(), 3);
}
TEST(WavefrontHost, CancelOverSeveralWorkersEqualsThosePasses) {
  GpuRenderOptions three = hostBackend();
  three.gpus = 3;
  expectCancelAfterPassesEqualsThosePasses(three, 2);
}
TEST(WavefrontHost, TimeLimitStopsAtTheEndOfAPass) { expectTimeLimitStopsAtTheFirstPass(hostBackend()); }
TEST(WavefrontHost, CancelledBeforeTheFirstWaveIsAnEmptyPartialImage) {
  RenderSettings settings;
  const Scene scene = loadTestScene("cornell-box.json", 16, 4, settings);
  settings.integrator = "raycast";
  CancelToken token;
  token.request();
  GpuRenderOptions o = hostBackend();
  o.cancel = &token;
  const Result<GpuRenderOutput> out = renderOnGpu(scene, settings, o);
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_EQ(out.value().completion, Completion::Cancelled);
  EXPECT_EQ(out.value().samplesAll, 0u);
  EXPECT_EQ(out.value().stats.number("rays.primary"), 0.0);
  for (const Rgb& p : out.value().image.pixels) EXPECT_EQ(p, Rgb(0.0f));
}
TEST(WavefrontHost, AovsOfTheWhittedSceneMatchCpu) { expectAovsMatchCpu(hostBackend(), "whitted.json", "whitted", 64); }
TEST(WavefrontHost, AovsOfTheCornellBoxMatchCpu) {
  expectAovsMatchCpu(hostBackend(), "cornell-box.json", "raycast", 48);
}
TEST(WavefrontHost, AovsOfTheGlassCornellBoxMatchCpu) {
  expectAovsMatchCpu(hostBackend(), "cornell-glass.json", "whitted", 48);
}

}  // namespace
}  // namespace penumbra::cuda
