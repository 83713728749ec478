#pragma once
// The range of every number in a scene's camera, render and radiosity
// sections, written once: the scene loader, the command line and the
// renderers check against these entries and say the same thing when a value
// is outside. Defaults live in engine/settings.h and engine/camera.h.
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "engine/settings.h"
#include "engine/status.h"

namespace penumbra {

struct IntLimit {
  std::string_view key;      // the scene key, "render.spp"
  std::string_view meaning;  // what the number is, for messages and --help
  std::int64_t min, max;
  std::int64_t multipleOf = 1;  // 2: only even values
};

struct RealLimit {
  std::string_view key;
  std::string_view meaning;
  double min, max;
  bool minIncluded = true, maxIncluded = true;
};

/// "" when `value` is allowed, else why not and what is, in words:
/// "it must be an integer from 1 to 1048576 (samples per pixel)".
std::string outOfRange(const IntLimit& limit, std::int64_t value);
/// NaN and infinities are always out of range.
std::string outOfRange(const RealLimit& limit, double value);

namespace limits {

inline constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
inline constexpr double kFloatMax = double(std::numeric_limits<float>::max());

inline constexpr IntLimit kResolution{"camera.resolution", "pixels along each side of the image", 1, 1 << 16};
/// The most pixels an image holds: what libpng and OpenEXR index with 32 bits.
inline constexpr std::int64_t kMaxPixels = std::int64_t(1) << 31;

inline constexpr IntLimit kSpp{"render.spp", "samples per pixel", 1, 1 << 20};
// High for the path tracer, whose Russian roulette ends paths long before;
// the Whitted tree stops at its own cap (shading/whitted_tree.h).
inline constexpr IntLimit kMaxDepth{"render.max_depth", "bounces; 0 shows only what primary rays see", 0, 1000000};
inline constexpr IntLimit kSeed{"render.seed", "the seed of every random choice", 0,
                                std::numeric_limits<std::int64_t>::max()};
inline constexpr RealLimit kMinWeight{"render.min_weight", "the throughput below which a ray-tree branch is cut",
                                      0.0, 1.0, true, false};
inline constexpr IntLimit kLightSamples{"render.light_samples", "shadow rays towards area lights per shading point", 1,
                                        1 << 16};
inline constexpr RealLimit kFilterRadius{"render.filter.radius", "the pixel filter's radius in pixels", 0.0, 64.0,
                                         false, true};
inline constexpr RealLimit kExposure{"render.exposure", "exposure in stops for .png/.jpg", -64.0, 64.0};
inline constexpr RealLimit kAmbient{"render.ambient", "ambient radiance times the diffuse reflectance", 0.0, 1e6};
inline constexpr RealLimit kAdaptive{"render.adaptive", "the contrast above which a pixel gets more samples; 0: off",
                                     0.0, 1.0};

inline constexpr RealLimit kMaxElementArea{"radiosity.max_element_area", "the largest element area; 0: no limit", 0.0,
                                           kFloatMax};
inline constexpr RealLimit kMaxElementEdge{"radiosity.max_element_edge", "the longest element edge; 0: no limit", 0.0,
                                           kFloatMax};
inline constexpr RealLimit kTessellationTolerance{
    "radiosity.tessellation_tolerance",
    "how far facets of curved solids may lie from the surface; 0: 1% of each solid's size", 0.0, kFloatMax};
inline constexpr IntLimit kHemicubeResolution{"radiosity.hemicube_resolution",
                                              "pixels along the hemicube's top face, an even number", 2, 8192, 2};
inline constexpr RealLimit kHemicubeSubdivide{
    "radiosity.hemicube_subdivide",
    "the largest element width over the distance to its nearest patches, for the hemicube; 0: off", 0.0, kFloatMax};
inline constexpr IntLimit kRaycastSamples{"radiosity.raycast_samples",
                                          "sample pairs per element pair (raycast), visibility rays per point "
                                          "(analytic)",
                                          1, 1 << 20};
inline constexpr RealLimit kTolerance{"radiosity.tolerance", "the relative residual at which the solver stops", 0.0,
                                      1.0, false, false};
inline constexpr IntLimit kMaxIterations{"radiosity.max_iterations", "the most solver iterations", 1, kIntMax};
inline constexpr RealLimit kAdaptiveThreshold{"radiosity.adaptive_threshold",
                                              "the radiosity contrast above which elements split; 0: off", 0.0,
                                              kFloatMax};
inline constexpr IntLimit kAdaptivePasses{"radiosity.adaptive_passes", "split-and-solve passes after the first", 0,
                                          64};
inline constexpr IntLimit kMaxElements{"radiosity.max_elements", "the most elements adaptive subdivision makes", 1,
                                       1 << 30};

}  // namespace limits

/// Every field against its limit; the first one outside as "render.spp is 0:
/// it must be ...". Renderers call this, so that an embedding program that
/// fills the structs itself gets the loader's rules.
Status validateSettings(const RenderSettings& settings);
Status validateSettings(const RadiositySettings& settings);

}  // namespace penumbra
