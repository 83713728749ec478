#pragma once
// The render settings that every renderer refuses, with the same messages:
// raytrace's render() and the GPU wavefront renderer (cuda/wavefront_scene.cpp)
// both check them before building anything. Host code, header-only so that
// cuda/ needs no link to raytrace.
#include <cmath>
#include <cstdint>
#include <string>

#include "engine/scene.h"
#include "engine/settings.h"
#include "engine/status.h"
#include "raytrace/filter_table.h"

namespace penumbra {

inline constexpr int kMaxRenderResolution = 1 << 16;
inline constexpr int kMaxRenderSpp = 1 << 20;

/// The smallest square count of samples at least spp, as RenderSettings documents.
inline std::uint32_t squareSampleCount(int spp) {
  std::uint32_t side = std::uint32_t(std::ceil(std::sqrt(double(spp))));
  while (side * side < std::uint32_t(spp)) ++side;
  while (side > 1 && (side - 1) * (side - 1) >= std::uint32_t(spp)) --side;
  return side * side;
}

/// The camera's resolution, spp and light_samples.
inline Status checkRenderSettings(const Scene& scene, const RenderSettings& settings) {
  const Camera& c = scene.camera;
  if (c.width < 1 || c.height < 1 || c.width > kMaxRenderResolution || c.height > kMaxRenderResolution)
    return Error{"the camera's resolution is " + std::to_string(c.width) + " x " + std::to_string(c.height) +
                 "; each side must be between 1 and " + std::to_string(kMaxRenderResolution) + " pixels"};
  if (settings.spp < 1 || settings.spp > kMaxRenderSpp)
    return Error{"spp is " + std::to_string(settings.spp) + "; it must be between 1 and " +
                 std::to_string(kMaxRenderSpp)};
  if (settings.lightSamples < 0)
    return Error{"light_samples is " + std::to_string(settings.lightSamples) + "; it must be 0 or more"};
  return {};
}

/// Radii that are not positive and finite.
inline Status checkFilterRadius(FilterKind kind, float radius) {
  if (!(radius > 0.0f) || !std::isfinite(radius))
    return Error{std::string("the ") + filterName(kind) + " filter's radius is " + std::to_string(radius) +
                 "; it must be a positive number of pixels (1.5 is usual)"};
  return {};
}

}  // namespace penumbra
