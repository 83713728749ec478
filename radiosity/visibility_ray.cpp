#include "radiosity/visibility_ray.h"

#include <algorithm>

namespace penumbra {

double visibilityMargin(const Scene& scene) {
  const Bounds3 b = scene.bounds();
  const double diagonal = b.empty() ? 1.0 : double(glm::length(b.diagonal()));
  return 1e-5 * diagonal;
}

std::optional<Ray> visibilityRay(const DVec3& aSurface, const DVec3& aNormal, const DVec3& bSurface,
                                 const DVec3& bNormal, double margin) {
  const DVec3 a = aSurface + margin * aNormal;
  const DVec3 b = bSurface + margin * bNormal;
  const DVec3 d = b - a;
  const double length = glm::length(d);
  if (length <= 0.0) return std::nullopt;
  const double trim = std::min(0.25, std::max(1e-4, margin / length));
  Ray ray;
  ray.origin = Vec3(a);
  ray.direction = Vec3(d);
  ray.tMin = float(trim);
  ray.tMax = float(1.0 - trim);
  return ray;
}

}  // namespace penumbra
