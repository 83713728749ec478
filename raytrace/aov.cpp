#include "raytrace/aov.h"

#include <algorithm>
#include <array>

#include "engine/rng.h"
#include "raytrace/camera_sample.h"
#include "raytrace/embree_scene.h"
#include "raytrace/integrator.h"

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

ImageLayer* findLayer(std::vector<ImageLayer>& layers, std::string_view name) {
  for (ImageLayer& l : layers)
    if (l.name == name) return &l;
  return nullptr;
}

/// What a denoiser takes as the surface's colour: the fraction of light it
/// reflects or transmits by any lobe but the glossy highlight.
Rgb albedoAt(const SurfaceHit& h, const Scene& scene) {
  const Material& m = scene.materials[h.material];
  const Rgb diffuse = m.diffuseAt(h.p, h.ng, h.uv, scene.textures);
  return glm::min(diffuse + m.mirror + m.transmission, Rgb(1.0f));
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

std::vector<std::span<std::byte>> AovTile::sumBytes() {
  return {std::as_writable_bytes(std::span(weightSum_)), std::as_writable_bytes(std::span(coverage_)),
          std::as_writable_bytes(std::span(albedo_)), std::as_writable_bytes(std::span(normal_)),
          std::as_writable_bytes(std::span(depth_))};
}

std::vector<std::span<const std::byte>> AovTile::sumBytes() const {
  return {std::as_bytes(std::span(weightSum_)), std::as_bytes(std::span(coverage_)), std::as_bytes(std::span(albedo_)),
          std::as_bytes(std::span(normal_)), std::as_bytes(std::span(depth_))};
}

void AovTile::reset(const TileRect& rect, AovSet aovs) {
  rect_ = rect;
  aovs_ = aovs;
  const std::size_t n = std::size_t(std::max(0, rect.width())) * std::size_t(std::max(0, rect.height()));
  const auto sized = [&](auto& v, auto value, bool wanted) { wanted ? v.assign(n, value) : v.clear(); };
  sized(weightSum_, 0.0, aovs.needsFirstHits());
  sized(coverage_, 0.0, aovs.has(Aov::Alpha));
  sized(albedo_, DVec3(0.0), aovs.has(Aov::Albedo));
  sized(normal_, DVec3(0.0), aovs.has(Aov::Normal));
  sized(depth_, kInfinity, aovs.has(Aov::Depth));
}

std::uint64_t AovTile::addSamples(const RenderContext& context, std::uint32_t sampleBegin, std::uint32_t sampleEnd) {
  if (!aovs_.needsFirstHits()) return 0;
  const std::uint32_t width = std::uint32_t(context.scene->camera.width);
  const Vec3 view = -context.camera->back;
  std::uint64_t rays = 0;
  for (int y = rect_.y0; y < rect_.y1; ++y)
    for (int x = rect_.x0; x < rect_.x1; ++x) {
      const std::size_t i = index(x, y);
      for (std::uint32_t s = sampleBegin; s < sampleEnd; ++s) {
        // The integrators' camera ray of this sample: the same sampler, the same first draws.
        PixelSampler sampler(context.sampler, context.settings.seed, std::uint32_t(y) * width + std::uint32_t(x),
                             s, context.samplesPerPixel);
        const CameraSample c =
            cameraSample(*context.camera, *context.filter, x, y, s, context.samplesPerPixel, sampler);
        if (!std::isfinite(c.filterWeight)) continue;
        const double w = double(c.filterWeight);
        weightSum_[i] += w;
        RayHit hit;
        ++rays;
        if (!context.embree->intersect(c.ray, hit)) continue;
        const SurfaceHit h = context.embree->surface(c.ray, hit);
        if (!coverage_.empty()) coverage_[i] += w;
        if (!albedo_.empty()) albedo_[i] += w * DVec3(albedoAt(h, *context.scene));
        if (!normal_.empty()) normal_[i] += w * DVec3(h.ns);
        if (!depth_.empty()) depth_[i] = std::min(depth_[i], glm::dot(h.p - context.camera->eye, view));
      }
    }
  return rays;
}

void AovTile::writeTo(std::vector<ImageLayer>& layers, const TileRect& window, const FilmTile& film) const {
  const auto put = [&](std::string_view name, auto&& valueAt) {
    ImageLayer* layer = findLayer(layers, name);
    if (!layer) return;
    const std::size_t channels = layer->channels.size();
    for (int y = rect_.y0; y < rect_.y1; ++y)
      for (int x = rect_.x0; x < rect_.x1; ++x) {
        const std::size_t out = window.index(x, y);
        valueAt(x, y, &layer->values[out * channels]);
      }
  };
  const auto mean = [&](const std::vector<DVec3>& sums, int x, int y, float* out) {
    const std::size_t i = index(x, y);
    const DVec3 v = weightSum_[i] != 0.0 ? sums[i] / weightSum_[i] : DVec3(0.0);
    for (int c = 0; c < 3; ++c) out[c] = float(v[c]);
  };
  if (aovs_.has(Aov::Alpha))
    put("alpha", [&](int x, int y, float* out) {
      const std::size_t i = index(x, y);
      // Negative filter lobes (Mitchell) can push the quotient past [0, 1].
      out[0] = weightSum_[i] != 0.0 ? std::clamp(float(coverage_[i] / weightSum_[i]), 0.0f, 1.0f) : 0.0f;
    });
  if (aovs_.has(Aov::Albedo)) put("albedo", [&](int x, int y, float* out) { mean(albedo_, x, y, out); });
  if (aovs_.has(Aov::Normal)) put("normal", [&](int x, int y, float* out) { mean(normal_, x, y, out); });
  if (aovs_.has(Aov::Depth)) put("depth", [&](int x, int y, float* out) { out[0] = depth_[index(x, y)]; });
  if (aovs_.has(Aov::Variance))
    put("variance", [&](int x, int y, float* out) {
      const Rgb v = film.variance(x, y);
      for (int c = 0; c < 3; ++c) out[c] = v[c];
    });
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

}  // namespace penumbra
