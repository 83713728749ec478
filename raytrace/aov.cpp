#include "raytrace/aov.h"

#include <algorithm>

#include "engine/rng.h"
#include "raytrace/camera_sample.h"
#include "raytrace/embree_scene.h"
#include "raytrace/integrator.h"

namespace penumbra {
namespace {

Rgb albedoAt(const SurfaceHit& h, const Scene& scene) {
  const Material& m = scene.materials[h.material];
  return aovAlbedo(m, m.diffuseAt(h.p, h.ng, h.uv, scene.textures));
}

}  // namespace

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
  if (layers.empty()) return;
  for (int y = rect_.y0; y < rect_.y1; ++y)
    for (int x = rect_.x0; x < rect_.x1; ++x) {
      const std::size_t i = index(x, y);
      AovPixel pixel;
      if (aovs_.needsFirstHits()) pixel.firstHitWeight = weightSum_[i];
      if (!coverage_.empty()) pixel.coverage = coverage_[i];
      if (!albedo_.empty()) pixel.albedo = albedo_[i];
      if (!normal_.empty()) pixel.normal = normal_[i];
      if (!depth_.empty()) pixel.depth = depth_[i];
      if (aovs_.has(Aov::Variance)) pixel.variance = film.variance(x, y);
      writeAovPixel(layers, window.index(x, y), pixel);
    }
}

}  // namespace penumbra
