#pragma once
// The one ray that decides whether two points on surfaces see each other,
// shared by every tracer of visibility (Embree on the CPU, the GPU traversal
// in cuda/), so that the CPU and GPU form factors trace the same rays.
#include <optional>

#include "engine/math.h"
#include "engine/ray.h"
#include "engine/scene.h"

namespace penumbra {

/// How far segment ends are lifted off their surfaces: 1e-5 of the scene's diagonal.
double visibilityMargin(const Scene& scene);

/// The segment from a to b with each end lifted along its normal by `margin`
/// and shortened at both ends by the same margin (at least 1e-4 of its
/// length, at most a quarter), as a ray with direction b - a and t in
/// (trim, 1 - trim). nullopt when the lifted ends coincide: nothing can lie between.
std::optional<Ray> visibilityRay(const DVec3& a, const DVec3& aNormal, const DVec3& b, const DVec3& bNormal,
                                 double margin);

}  // namespace penumbra
