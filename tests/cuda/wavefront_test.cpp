// The wavefront renderer's CUDA backend: the shipped scenes against
// raytrace's render() and against the host backend (the same stage
// functions on the CPU). Skips without a device.
#include <gtest/gtest.h>

#include "cuda/device.h"
#include "cuda/wavefront.h"
#include "wavefront_reference.h"
#include "wavefront_stops.h"

namespace penumbra::cuda {
namespace {

#define SKIP_WITHOUT_CUDA_DEVICE()                                                          \
  if (deviceCount() == 0) GTEST_SKIP() << "no CUDA device: " << deviceDescription(0)      \
                                       << "; the device tests run on a machine with a GPU"

struct SceneCase {
  const char* file;
  const char* integrator;  // nullptr: the scene's own
  int width;
  int spp;
};

void expectDeviceMatches(const SceneCase& c) {
  RenderSettings settings;
  const Scene scene = loadTestScene(c.file, c.width, c.spp, settings);
  if (c.integrator) settings.integrator = c.integrator;
  const Image cpu = renderOnCpu(scene, settings);
  GpuRenderOptions hostOptions;
  hostOptions.backend = GpuBackend::Host;
  const Result<GpuRenderOutput> host = renderOnGpu(scene, settings, hostOptions);
  ASSERT_TRUE(host.ok()) << host.error().message;
  const Result<GpuRenderOutput> device = renderOnGpu(scene, settings, GpuRenderOptions{});
  ASSERT_TRUE(device.ok()) << device.error().message;
  const Image& image = device.value().image;
  ASSERT_EQ(image.width, cpu.width);
  ASSERT_EQ(image.height, cpu.height);
  const double vsCpu = psnr(cpu, image);
  const double vsHost = psnr(host.value().image, image);
  EXPECT_GE(vsCpu, 40.0) << c.file;
  // The same stages; only FMA contraction and the kernels' math library differ.
  EXPECT_GE(vsHost, 50.0) << c.file;
  const Stats& stats = device.value().stats;
  EXPECT_EQ(stats.number("rays.primary"), host.value().stats.number("rays.primary"));
  EXPECT_GT(stats.number("gpu.kernel_ms.trace_primary"), 0.0);
  std::printf("[ device ] %s %s %dx%d %d spp: PSNR %.1f dB vs CPU, %.1f dB vs host backend "
              "(%zu pixels differ from host by > 1e-3); %.3f ms in kernels, primary %.0f Mrays/s\n",
              c.file, settings.integrator.c_str(), image.width, image.height, c.spp, vsCpu, vsHost,
              differingPixels(host.value().image, image, 1e-3), stats.number("gpu.kernel_ms_total"),
              stats.number("rays.primary_mrays_per_second"));
}

TEST(WavefrontDevice, WhittedSceneMatchesCpuAndHost) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectDeviceMatches({"whitted.json", "whitted", 160, 4});
}

TEST(WavefrontDevice, CornellBoxRaycastMatchesCpuAndHost) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectDeviceMatches({"cornell-box.json", "raycast", 128, 4});
}

TEST(WavefrontDevice, CornellBoxWhittedMatchesCpuAndHost) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectDeviceMatches({"cornell-box.json", "whitted", 128, 4});
}

TEST(WavefrontDevice, CornellGlassMatchesCpuAndHost) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectDeviceMatches({"cornell-glass.json", "whitted", 128, 4});
}

TEST(WavefrontDevice, ManyWavesGiveTheImageOfOne) {
  SKIP_WITHOUT_CUDA_DEVICE();
  RenderSettings settings;
  const Scene scene = loadTestScene("cornell-glass.json", 64, 4, settings);
  settings.integrator = "whitted";  // the scene names hybrid, which the GPU does not render
  const Result<GpuRenderOutput> one = renderOnGpu(scene, settings, GpuRenderOptions{});
  GpuRenderOptions small;
  small.maxPathsPerWave = 1000;  // one sample of every pixel per wave
  const Result<GpuRenderOutput> many = renderOnGpu(scene, settings, small);
  ASSERT_TRUE(one.ok() && many.ok());
  EXPECT_EQ(many.value().stats.number("render.waves"), 4);
  EXPECT_EQ(psnr(one.value().image, many.value().image), INFINITY);
}

}  // namespace
}  // namespace penumbra::cuda

namespace penumbra::cuda {
namespace {

TEST(WavefrontDevice, TwoVirtualGpusGiveTheImageOfOne) {
  SKIP_WITHOUT_CUDA_DEVICE();
  RenderSettings settings;
  const Scene scene = loadTestScene("cornell-glass.json", 96, 4, settings);
  settings.integrator = "whitted";  // the scene names hybrid, which the GPU does not render
  const Result<GpuRenderOutput> one = renderOnGpu(scene, settings, GpuRenderOptions{});
  GpuRenderOptions two;
  two.gpus = 2;
  two.forceVirtualGpus = 2;  // two workers on device 0
  const Result<GpuRenderOutput> split = renderOnGpu(scene, settings, two);
  ASSERT_TRUE(one.ok()) << one.error().message;
  ASSERT_TRUE(split.ok()) << split.error().message;
  EXPECT_EQ(split.value().stats.number("gpu.count"), 2);
  EXPECT_EQ(one.value().image.pixels, split.value().image.pixels);
}

TEST(WavefrontDevice, EveryVisibleGpuGivesTheImageOfOne) {
  SKIP_WITHOUT_CUDA_DEVICE();
  if (deviceCount() < 2) GTEST_SKIP() << "one GPU visible; the real multi-GPU split needs two or more";
  RenderSettings settings;
  const Scene scene = loadTestScene("cornell-glass.json", 96, 4, settings);
  settings.integrator = "whitted";  // the scene names hybrid, which the GPU does not render
  const Result<GpuRenderOutput> one = renderOnGpu(scene, settings, GpuRenderOptions{});
  GpuRenderOptions all;
  all.gpus = 0;
  const Result<GpuRenderOutput> split = renderOnGpu(scene, settings, all);
  ASSERT_TRUE(one.ok() && split.ok());
  EXPECT_EQ(one.value().image.pixels, split.value().image.pixels);
}

}  // namespace
}  // namespace penumbra::cuda

namespace penumbra::cuda {
namespace {

// tests/cuda/wavefront_stops.h on the device (the host backend runs them in wavefront_host_test.cpp).
TEST(WavefrontDevice, ProgressRisesToOne) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectProgressReachesOne(GpuRenderOptions{}, 0.0f);
  expectProgressReachesOne(GpuRenderOptions{}, 0.1f);
}
TEST(WavefrontDevice, CancelAfterPassesEqualsThosePasses) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectCancelAfterPassesEqualsThosePasses(GpuRenderOptions{}, 1);
  expectCancelAfterPassesEqualsThosePasses(GpuRenderOptions{}, 3);
  GpuRenderOptions two;
  two.gpus = 2;
  two.forceVirtualGpus = 2;
  expectCancelAfterPassesEqualsThosePasses(two, 2);
}
TEST(WavefrontDevice, TimeLimitStopsAtTheEndOfAPass) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectTimeLimitStopsAtTheFirstPass(GpuRenderOptions{});
}
TEST(WavefrontDevice, AovsMatchCpu) {
  SKIP_WITHOUT_CUDA_DEVICE();
  expectAovsMatchCpu(GpuRenderOptions{}, "whitted.json", "whitted", 64);
  expectAovsMatchCpu(GpuRenderOptions{}, "cornell-box.json", "raycast", 48);
  expectAovsMatchCpu(GpuRenderOptions{}, "cornell-glass.json", "whitted", 48);
}

}  // namespace
}  // namespace penumbra::cuda
