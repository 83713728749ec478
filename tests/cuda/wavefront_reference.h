#pragma once
// What the wavefront renderer's tests compare against: raytrace's render()
// of the same scene, settings and seed, and the PSNR between two images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cuda/wavefront.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader.h"
#include "raytrace/renderer.h"

namespace penumbra::cuda {

/// PSNR in dB of `test` against `reference`, over every channel of every
/// pixel, each clamped to [0, 1] first (what a display-referred image shows
/// before its transfer curve; emitters seen directly would otherwise set the
/// peak). Identical images give +inf.
inline double psnr(const Image& reference, const Image& test) {
  double sum = 0.0;
  for (std::size_t i = 0; i < reference.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double a = std::clamp(double(reference.pixels[i][c]), 0.0, 1.0);
      const double b = std::clamp(double(test.pixels[i][c]), 0.0, 1.0);
      sum += (a - b) * (a - b);
    }
  const double mse = sum / (3.0 * double(reference.pixels.size()));
  return mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : INFINITY;
}

/// Pixels whose channels differ by more than `tolerance` (absolute, on clamped values).
inline std::size_t differingPixels(const Image& a, const Image& b, double tolerance) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    bool differs = false;
    for (int c = 0; c < 3; ++c)
      differs |= std::fabs(std::clamp(double(a.pixels[i][c]), 0.0, 1.0) -
                           std::clamp(double(b.pixels[i][c]), 0.0, 1.0)) > tolerance;
    n += differs ? 1 : 0;
  }
  return n;
}

/// A shipped scene at a test-sized resolution (same aspect ratio), with `spp` samples.
inline Scene loadTestScene(const std::string& name, int width, int spp, RenderSettings& settings) {
  Diagnostics diagnostics;
  Result<Scene> loaded = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name, diagnostics);
  EXPECT_TRUE(loaded.ok()) << (loaded.ok() ? "" : loaded.error().message);
  if (!loaded.ok()) return Scene{};
  Scene scene = std::move(loaded.value());
  const float aspect = scene.camera.aspect();
  scene.camera.width = width;
  scene.camera.height = std::max(1, int(std::lround(float(width) / aspect)));
  settings = scene.render;
  settings.spp = spp;
  return scene;
}

inline Image renderOnCpu(const Scene& scene, const RenderSettings& settings) {
  RenderOptions options;
  options.settings = settings;
  options.threads = 2;
  options.showProgress = false;
  Result<RenderOutput> out = render(scene, options);
  EXPECT_TRUE(out.ok()) << (out.ok() ? "" : out.error().message);
  return out.ok() ? std::move(out.value().image) : Image{};
}

}  // namespace penumbra::cuda
