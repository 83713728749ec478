#include "raytrace/area_lights.h"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace penumbra {

namespace {

std::uint64_t surfaceKey(SurfaceKind kind, std::uint32_t object, std::uint32_t primitive) {
  return (std::uint64_t(kind) << 62) | (std::uint64_t(object) << 32) | primitive;
}

SurfaceKind surfaceKind(EmitterOrigin origin) {
  switch (origin) {
    case EmitterOrigin::MeshTriangle: return SurfaceKind::Mesh;
    case EmitterOrigin::PolygonTriangle: return SurfaceKind::Polygon;
    case EmitterOrigin::Shape: return SurfaceKind::Shape;
  }
  return SurfaceKind::Shape;
}

}  // namespace

AreaLights AreaLights::build(const Scene& scene) {
  AreaLights lights;
  lights.scene_ = &scene;
  lights.set_ = gatherAreaEmitters(scene);
  for (std::size_t i = 0; i < lights.set_.sources.size(); ++i) {
    const EmitterSource& source = lights.set_.sources[i];
    lights.emitterOfSurface_[surfaceKey(surfaceKind(source.origin), source.object, source.primitive)] =
        std::uint32_t(i);
  }
  if (lights.set_.planes > 0)
    spdlog::warn("{} emissive plane(s) can not be sampled as area lights (infinite area); they light the scene "
                 "only where rays see them directly",
                 lights.set_.planes);
  return lights;
}

std::size_t AreaLights::triangleCount() const {
  return std::size_t(std::count_if(set_.sources.begin(), set_.sources.end(),
                                   [](const EmitterSource& s) { return s.origin != EmitterOrigin::Shape; }));
}

EmitterShape AreaLights::shapeAt(std::uint32_t i) const {
  const ShapeInstance& s = scene_->shapes[i];
  return EmitterShape{&s.shape, &s.worldFromObject, s.worldFromObject.isIdentity()};
}

bool AreaLights::sample(const Vec3& ref, float uSelect, Vec2 uPoint, AreaLightSample& out) const {
  return sampleAreaEmitters(set_.view(), [this](std::uint32_t i) { return shapeAt(i); }, ref, uSelect, uPoint, out);
}

float AreaLights::pdf(const SurfaceHit& h, const Vec3& ref) const {
  const auto it = emitterOfSurface_.find(surfaceKey(h.kind, h.object, h.primitive));
  if (it == emitterOfSurface_.end()) return 0.0f;
  return areaEmitterPdf(set_.view(), [this](std::uint32_t i) { return shapeAt(i); }, it->second, h.p, h.ng, ref);
}

}  // namespace penumbra
