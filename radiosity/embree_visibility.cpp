#include "radiosity/embree_visibility.h"

#include "radiosity/visibility_ray.h"
#include "raytrace/embree_scene.h"

namespace penumbra {

Result<std::unique_ptr<EmbreeVisibility>> EmbreeVisibility::build(const Scene& scene) {
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
  if (!built) return built.error();
  return std::unique_ptr<EmbreeVisibility>(new EmbreeVisibility(std::move(built.value()), visibilityMargin(scene)));
}

EmbreeVisibility::EmbreeVisibility(std::unique_ptr<EmbreeScene> embree, double margin)
    : embree_(std::move(embree)), margin_(margin) {}

EmbreeVisibility::~EmbreeVisibility() = default;

bool EmbreeVisibility::visible(const DVec3& aSurface, const DVec3& aNormal, const DVec3& bSurface,
                               const DVec3& bNormal) const {
  // The ray the GPU form factors trace too (radiosity/visibility_ray.h).
  const std::optional<Ray> ray = visibilityRay(aSurface, aNormal, bSurface, bNormal, margin_);
  return !ray || !embree_->occluded(*ray);
}

}  // namespace penumbra
