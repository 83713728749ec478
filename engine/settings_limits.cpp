#include "engine/settings_limits.h"

#include <fmt/format.h>

#include <cmath>

namespace penumbra {
namespace {

std::string realText(double v) {
  if (v >= limits::kFloatMax) return "any size";
  return fmt::format("{:g}", v);
}

Status check(std::string_view key, double value, const std::string& why) {
  if (why.empty()) return {};
  return Error{fmt::format("{} is {}: {}", key, fmt::format("{:g}", value), why)};
}

}  // namespace

std::string outOfRange(const IntLimit& limit, std::int64_t value) {
  if (value >= limit.min && value <= limit.max && value % limit.multipleOf == 0) return {};
  if (value >= limit.min && value <= limit.max)
    return fmt::format("{} must be an even integer from {} to {}", limit.meaning, limit.min, limit.max);
  if (limit.max >= limits::kIntMax) return fmt::format("{} must be at least {}", limit.meaning, limit.min);
  return fmt::format("{} must be an integer from {} to {}", limit.meaning, limit.min, limit.max);
}

std::string outOfRange(const RealLimit& limit, double value) {
  const bool aboveMin = limit.minIncluded ? value >= limit.min : value > limit.min;
  const bool belowMax = limit.maxIncluded ? value <= limit.max : value < limit.max;
  if (std::isfinite(value) && aboveMin && belowMax) return {};
  if (limit.max >= limits::kFloatMax && limit.min == 0.0 && limit.minIncluded)
    return fmt::format("it must not be negative ({}), and finite", limit.meaning);
  if (limit.max >= limits::kFloatMax)
    return fmt::format("it must be a finite number {} {} ({})", limit.minIncluded ? "of at least" : "greater than",
                       realText(limit.min), limit.meaning);
  return fmt::format("it is outside {}{}, {}{} ({})", limit.minIncluded ? "[" : "(", realText(limit.min),
                     realText(limit.max), limit.maxIncluded ? "]" : ")", limit.meaning);
}

Status validateSettings(const RenderSettings& s) {
  using namespace limits;
  for (const auto& [limit, value] : {std::pair{kSpp, std::int64_t(s.spp)}, std::pair{kMaxDepth, std::int64_t(s.maxDepth)},
                                     std::pair{kLightSamples, std::int64_t(s.lightSamples)}})
    if (Status st = check(limit.key, double(value), outOfRange(limit, value)); !st) return st;
  if (s.seed > std::uint64_t(kSeed.max))
    return Error{fmt::format("{} is {}: {}", kSeed.key, s.seed, outOfRange(kSeed, -1))};
  for (const auto& [limit, value] :
       {std::pair{kMinWeight, double(s.minWeight)}, std::pair{kFilterRadius, double(s.filterRadius)},
        std::pair{kExposure, double(s.exposure)}, std::pair{kAmbient, double(s.ambient)},
        std::pair{kAdaptive, double(s.adaptiveThreshold)}})
    if (Status st = check(limit.key, value, outOfRange(limit, value)); !st) return st;
  return {};
}

Status validateSettings(const RadiositySettings& s) {
  using namespace limits;
  for (const auto& [limit, value] :
       {std::pair{kHemicubeResolution, std::int64_t(s.hemicubeResolution)},
        std::pair{kRaycastSamples, std::int64_t(s.raycastSamples)},
        std::pair{kMaxIterations, std::int64_t(s.maxIterations)},
        std::pair{kAdaptivePasses, std::int64_t(s.adaptivePasses)}, std::pair{kMaxElements, std::int64_t(s.maxElements)}})
    if (Status st = check(limit.key, double(value), outOfRange(limit, value)); !st) return st;
  for (const auto& [limit, value] :
       {std::pair{kMaxElementArea, s.maxElementArea}, std::pair{kMaxElementEdge, s.maxElementEdge},
        std::pair{kTessellationTolerance, s.tessellationTolerance}, std::pair{kTolerance, s.tolerance},
        std::pair{kAdaptiveThreshold, s.adaptiveThreshold}, std::pair{kHemicubeSubdivide, s.hemicubeSubdivide}})
    if (Status st = check(limit.key, value, outOfRange(limit, value)); !st) return st;
  return {};
}

}  // namespace penumbra
