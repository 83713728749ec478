#pragma once
// The render settings that every renderer refuses, with the same messages:
// raytrace's render() and the GPU wavefront renderer (cuda/wavefront_scene.cpp)
// both check them before building anything. Host code, header-only, in
// engine/ because both back ends link it.
#include <cmath>
#include <cstdint>
#include <string>

#include "engine/scene.h"
#include "engine/setting_names.h"
#include "engine/settings.h"
#include "engine/settings_limits.h"
#include "engine/status.h"

namespace penumbra {

/// The smallest square count of samples at least spp, as RenderSettings documents.
inline std::uint32_t squareSampleCount(int spp) {
  std::uint32_t side = std::uint32_t(std::ceil(std::sqrt(double(spp))));
  while (side * side < std::uint32_t(spp)) ++side;
  while (side > 1 && (side - 1) * (side - 1) >= std::uint32_t(spp)) --side;
  return side * side;
}

/// The camera's resolution and every render setting, against engine/settings_limits.h.
inline Status checkRenderSettings(const Scene& scene, const RenderSettings& settings) {
  const Camera& c = scene.camera;
  const IntLimit& side = limits::kResolution;
  if (!outOfRange(side, c.width).empty() || !outOfRange(side, c.height).empty())
    return Error{"the camera's resolution is " + std::to_string(c.width) + " x " + std::to_string(c.height) +
                 "; each side must be between " + std::to_string(side.min) + " and " + std::to_string(side.max) +
                 " pixels"};
  return validateSettings(settings);
}

/// Radii that are not positive and finite.
inline Status checkFilterRadius(FilterKind kind, float radius) {
  if (!(radius > 0.0f) || !std::isfinite(radius))
    return Error{"the " + std::string(settingName(kind)) + " filter's radius is " + std::to_string(radius) +
                 "; it must be a positive number of pixels (1.5 is usual)"};
  return {};
}

}  // namespace penumbra
