#include "raytrace/area_lights.h"

#include <spdlog/spdlog.h>

namespace penumbra {

AreaLights AreaLights::build(const Scene& scene) {
  AreaLights lights;
  lights.scene_ = &scene;
  lights.set_ = gatherAreaEmitters(scene);
  if (lights.set_.planes > 0)
    spdlog::warn("{} emissive plane(s) can not be sampled as area lights (infinite area); they light the scene "
                 "only where rays see them directly",
                 lights.set_.planes);
  return lights;
}

bool AreaLights::sample(const Vec3& ref, float uSelect, Vec2 uPoint, AreaLightSample& out) const {
  const auto shapeAt = [this](std::uint32_t i) {
    const ShapeInstance& s = scene_->shapes[i];
    return EmitterShape{&s.shape, &s.worldFromObject, s.worldFromObject.isIdentity()};
  };
  return sampleAreaEmitters(set_.view(), shapeAt, ref, uSelect, uPoint, out);
}

}  // namespace penumbra
