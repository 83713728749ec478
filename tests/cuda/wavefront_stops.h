#pragma once
// What the wavefront renderer promises about stopping and layers, checked on
// a backend given by the caller: the host backend in tests/cuda/wavefront_host_test.cpp
// (no GPU needed), the device in tests/cuda/wavefront_test.cpp.
#include <gtest/gtest.h>

#include <mutex>
#include <utility>
#include <vector>

#include "cuda/wavefront.h"
#include "engine/sample_passes.h"
#include "wavefront_reference.h"

namespace penumbra::cuda {

/// Progress rises by whole waves to exactly the total, which stays the same.
inline void expectProgressReachesOne(const GpuRenderOptions& backend, float adaptive) {
  RenderSettings settings;
  const Scene scene = loadTestScene("whitted.json", 32, 16, settings);
  settings.integrator = "whitted";
  settings.adaptiveThreshold = adaptive;
  std::mutex lock;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> calls;
  GpuRenderOptions o = backend;
  o.onProgress = [&](std::uint64_t done, std::uint64_t total) {
    std::lock_guard<std::mutex> guard(lock);
    calls.emplace_back(done, total);
  };
  const Result<GpuRenderOutput> out = renderOnGpu(scene, settings, o);
  ASSERT_TRUE(out.ok()) << out.error().message;
  // A wave per pass; adaptive sampling's first round is one pass, then its extra round.
  ASSERT_GE(calls.size(), adaptive > 0.0f ? 2u : samplePasses(16).size());
  const std::uint64_t pixels = std::uint64_t(scene.camera.width) * std::uint64_t(scene.camera.height);
  EXPECT_EQ(calls.front().second, adaptive > 0.0f ? pixels * 16 * 4 : pixels * 16);
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(calls[i].second, calls.front().second);
    if (i > 0) {
      EXPECT_GT(calls[i].first, calls[i - 1].first) << "call " << i;
    }
  }
  EXPECT_EQ(calls.back().first, calls.back().second);
  EXPECT_FALSE(out.value().partial());
  EXPECT_EQ(out.value().samplesAll, 16u);
}

/// A render cancelled once k sample passes are done holds exactly those
/// passes: its image and layers are those of a render asked for k passes,
/// bit for bit, and are not the whole render's.
inline void expectCancelAfterPassesEqualsThosePasses(const GpuRenderOptions& backend, std::uint32_t k) {
  RenderSettings settings;
  const Scene scene = loadTestScene("cornell-glass.json", 24, 16, settings);
  settings.integrator = "whitted";  // the scene names hybrid, which the GPU does not render
  const std::uint64_t pixels = std::uint64_t(scene.camera.width) * std::uint64_t(scene.camera.height);
  const std::uint32_t end = samplePasses(16)[k - 1].second;
  GpuRenderOptions o = backend;
  o.aovs = AovSet::parse("alpha,albedo,normal,depth,variance").value();
  CancelToken token;
  o.cancel = &token;
  o.onProgress = [&](std::uint64_t done, std::uint64_t) {
    if (done >= pixels * end) token.request();
  };
  const Result<GpuRenderOutput> stopped = renderOnGpu(scene, settings, o);
  ASSERT_TRUE(stopped.ok()) << stopped.error().message;
  EXPECT_EQ(stopped.value().completion, Completion::Cancelled);
  EXPECT_EQ(stopped.value().samplesAll, end);
  EXPECT_EQ(stopped.value().samplesMost, end);
  EXPECT_EQ(stopped.value().stats.number("render.samples_done"), double(end));

  GpuRenderOptions r = backend;
  r.aovs = o.aovs;
  r.maxPasses = k;
  const Result<GpuRenderOutput> reference = renderOnGpu(scene, settings, r);
  ASSERT_TRUE(reference.ok()) << reference.error().message;
  EXPECT_FALSE(reference.value().partial());
  EXPECT_EQ(stopped.value().image.pixels, reference.value().image.pixels) << k << " passes";
  ASSERT_EQ(stopped.value().image.layers.size(), 5u);
  for (std::size_t l = 0; l < 5; ++l)
    EXPECT_EQ(stopped.value().image.layers[l].values, reference.value().image.layers[l].values)
        << stopped.value().image.layers[l].name;

  const Result<GpuRenderOutput> whole = renderOnGpu(scene, settings, backend);
  ASSERT_TRUE(whole.ok()) << whole.error().message;
  EXPECT_NE(whole.value().image.pixels, stopped.value().image.pixels);
}

/// A time limit already reached stops after the first pass, marked so.
inline void expectTimeLimitStopsAtTheFirstPass(const GpuRenderOptions& backend) {
  RenderSettings settings;
  const Scene scene = loadTestScene("cornell-box.json", 24, 64, settings);
  settings.integrator = "raycast";
  GpuRenderOptions o = backend;
  o.timeLimitSeconds = 1e-9;
  const Result<GpuRenderOutput> stopped = renderOnGpu(scene, settings, o);
  ASSERT_TRUE(stopped.ok()) << stopped.error().message;
  EXPECT_EQ(stopped.value().completion, Completion::TimeLimit);
  EXPECT_EQ(stopped.value().samplesAll, 1u);
  EXPECT_EQ(stopped.value().stats.find("render.partial") != nullptr, true);
  GpuRenderOptions r = backend;
  r.maxPasses = 1;
  const Result<GpuRenderOutput> reference = renderOnGpu(scene, settings, r);
  ASSERT_TRUE(reference.ok()) << reference.error().message;
  EXPECT_EQ(stopped.value().image.pixels, reference.value().image.pixels);
}

/// Pixels of layer `name` whose channels differ by more than `tolerance`
/// (relative to max(1, |cpu|)); both must have the layer.
inline std::size_t differingLayerPixels(const Image& cpu, const Image& gpu, const std::string& name,
                                        double tolerance, double& largest) {
  const ImageLayer* a = cpu.layer(name);
  const ImageLayer* b = gpu.layer(name);
  EXPECT_TRUE(a && b) << name;
  if (!a || !b) return ~std::size_t(0);
  EXPECT_EQ(a->channels, b->channels);
  const std::size_t channels = a->channels.size();
  std::size_t n = 0;
  largest = 0.0;
  for (std::size_t i = 0; i * channels < a->values.size(); ++i) {
    bool differs = false;
    for (std::size_t c = 0; c < channels; ++c) {
      const double x = a->values[i * channels + c], y = b->values[i * channels + c];
      if (x == y) continue;  // +inf depth of a missed pixel included
      const double d = std::fabs(x - y) / std::max(1.0, std::fabs(x));
      largest = std::max(largest, d);
      differs |= !(d <= tolerance);
    }
    n += differs ? 1 : 0;
  }
  return n;
}

/// Each AOV layer against raytrace's (raytrace/aov.cpp, its own first-hit
/// pass through Embree): equal up to float rounding of the hit point, with a
/// pixel in a thousand let through for a ray grazing an edge that takes the
/// other triangle (none does in these scenes on the host backend).
inline void expectAovsMatchCpu(const GpuRenderOptions& backend, const char* file, const char* integrator,
                               int width) {
  RenderSettings settings;
  const Scene scene = loadTestScene(file, width, 4, settings);
  settings.integrator = integrator;
  const AovSet aovs = AovSet::parse("alpha,albedo,normal,depth,variance").value();
  RenderOptions cpuOptions;
  cpuOptions.settings = settings;
  cpuOptions.threads = 2;
  cpuOptions.showProgress = false;
  cpuOptions.aovs = aovs;
  const Result<RenderOutput> cpu = render(scene, cpuOptions);
  ASSERT_TRUE(cpu.ok()) << cpu.error().message;
  GpuRenderOptions o = backend;
  o.aovs = aovs;
  const Result<GpuRenderOutput> gpu = renderOnGpu(scene, settings, o);
  ASSERT_TRUE(gpu.ok()) << gpu.error().message;
  const Image& a = cpu.value().image;
  const Image& b = gpu.value().image;
  ASSERT_EQ(b.layers.size(), a.layers.size());
  for (std::size_t l = 0; l < a.layers.size(); ++l) EXPECT_EQ(b.layers[l].name, a.layers[l].name);
  const std::size_t pixels = a.pixels.size();
  // Depth is a float dot product of the hit point; the rest are sums of the same values in the same order.
  for (const char* name : {"alpha", "albedo", "normal", "depth", "variance"}) {
    double largest = 0.0;
    const std::size_t differing = differingLayerPixels(a, b, name, 1e-5, largest);
    EXPECT_LE(differing, pixels / 1000) << file << " " << integrator << " " << name;
    std::printf("[ AOV vs CPU ] %s %s %s: %zu of %zu pixels differ by > 1e-5 (largest %.2g)\n", file, integrator,
                name, differing, pixels, largest);
  }
  // Asking for layers changes no pixel of the image.
  const Result<GpuRenderOutput> plain = renderOnGpu(scene, settings, backend);
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  EXPECT_EQ(plain.value().image.pixels, b.pixels);
}

}  // namespace penumbra::cuda
