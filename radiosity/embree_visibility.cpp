#include "radiosity/embree_visibility.h"

#include <algorithm>

#include "raytrace/embree_scene.h"

namespace penumbra {

Result<std::unique_ptr<EmbreeVisibility>> EmbreeVisibility::build(const Scene& scene) {
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
  if (!built) return built.error();
  const Bounds3 b = scene.bounds();
  const double diagonal = b.empty() ? 1.0 : double(glm::length(b.diagonal()));
  return std::unique_ptr<EmbreeVisibility>(new EmbreeVisibility(std::move(built.value()), 1e-5 * diagonal));
}

EmbreeVisibility::EmbreeVisibility(std::unique_ptr<EmbreeScene> embree, double margin)
    : embree_(std::move(embree)), margin_(margin) {}

EmbreeVisibility::~EmbreeVisibility() = default;

bool EmbreeVisibility::visible(const DVec3& aSurface, const DVec3& aNormal, const DVec3& bSurface,
                               const DVec3& bNormal) const {
  const DVec3 a = aSurface + margin_ * aNormal;
  const DVec3 b = bSurface + margin_ * bNormal;
  const DVec3 d = b - a;
  const double length = glm::length(d);
  if (length <= 0.0) return true;
  const double trim = std::min(0.25, std::max(1e-4, margin_ / length));
  Ray ray;
  ray.origin = Vec3(a);
  ray.direction = Vec3(d);
  ray.tMin = float(trim);
  ray.tMax = float(1.0 - trim);
  return !embree_->occluded(ray);
}

}  // namespace penumbra
