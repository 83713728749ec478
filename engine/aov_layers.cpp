#include "engine/aov_layers.h"

#include <algorithm>
#include <array>

namespace penumbra {
namespace {

struct AovName {
  std::string_view name;
  Aov aov;
};

// The order of the layers in an image and in messages.
constexpr std::array<AovName, 5> kAovs{{{"alpha", Aov::Alpha},
                                        {"albedo", Aov::Albedo},
                                        {"normal", Aov::Normal},
                                        {"depth", Aov::Depth},
                                        {"variance", Aov::Variance}}};

std::vector<std::string> channelsOf(Aov aov) {
  switch (aov) {
    case Aov::Alpha: return {"A"};
    case Aov::Albedo: return {"albedo.R", "albedo.G", "albedo.B"};
    case Aov::Normal: return {"N.X", "N.Y", "N.Z"};
    case Aov::Depth: return {"Z"};
    case Aov::Variance: return {"variance.R", "variance.G", "variance.B"};
  }
  return {};
}

void putMean(const DVec3& sum, double weight, float* out) {
  const DVec3 v = weight != 0.0 ? sum / weight : DVec3(0.0);
  for (int c = 0; c < 3; ++c) out[c] = float(v[c]);
}

}  // namespace

Result<AovSet> AovSet::parse(std::string_view list) {
  AovSet set;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view item = list.substr(start, comma - start);
    const auto known = std::find_if(kAovs.begin(), kAovs.end(), [&](const AovName& a) { return a.name == item; });
    if (known == kAovs.end())
      return Error{"unknown AOV \"" + std::string(item) + "\"; the AOVs are " + names() +
                   " (comma-separated, e.g. --aov albedo,normal)"};
    set.add(known->aov);
    start = comma + 1;
  }
  return set;
}

std::string AovSet::names() {
  std::string out;
  for (const AovName& a : kAovs) out += (out.empty() ? "" : ", ") + std::string(a.name);
  return out;
}

AovSet AovSet::fromBits(std::uint8_t bits) {
  AovSet set;
  for (const AovName& a : kAovs)
    if ((bits & std::uint8_t(a.aov)) != 0) set.add(a.aov);
  return set;
}

std::vector<ImageLayer> makeAovLayers(AovSet aovs, int width, int height) {
  std::vector<ImageLayer> layers;
  for (const AovName& a : kAovs) {
    if (!aovs.has(a.aov)) continue;
    ImageLayer layer{std::string(a.name), channelsOf(a.aov), {}};
    layer.values.assign(std::size_t(width) * std::size_t(height) * layer.channels.size(),
                        a.aov == Aov::Depth ? kInfinity : 0.0f);
    layers.push_back(std::move(layer));
  }
  return layers;
}

void writeAovPixel(std::vector<ImageLayer>& layers, std::size_t index, const AovPixel& p) {
  for (ImageLayer& layer : layers) {
    float* out = &layer.values[index * layer.channels.size()];
    if (layer.name == "alpha") {
      // Negative filter lobes (Mitchell) can push the quotient past [0, 1].
      out[0] = p.firstHitWeight != 0.0 ? std::clamp(float(p.coverage / p.firstHitWeight), 0.0f, 1.0f) : 0.0f;
    } else if (layer.name == "albedo") {
      putMean(p.albedo, p.firstHitWeight, out);
    } else if (layer.name == "normal") {
      putMean(p.normal, p.firstHitWeight, out);
    } else if (layer.name == "depth") {
      out[0] = p.depth;
    } else if (layer.name == "variance") {
      for (int c = 0; c < 3; ++c) out[c] = p.variance[c];
    }
  }
}

Rgb weightedMeanVariance(const DVec3& weightedSum, double weightSum, const DVec3& squaredWeightedSquares,
                         const DVec3& squaredWeightedSum, double squaredWeightSum) {
  if (weightSum == 0.0) return Rgb(0.0f);
  const DVec3 mean = weightedSum / weightSum;
  const DVec3 spread = squaredWeightedSquares - 2.0 * mean * squaredWeightedSum + mean * mean * squaredWeightSum;
  return Rgb(glm::max(spread, DVec3(0.0)) / (weightSum * weightSum));
}

}  // namespace penumbra
