#pragma once
// A ray and the origin offset that keeps secondary rays off the surface they
// leave, derived from the hit point's floating-point error bound (pbrt-v4,
// "Robust spawned ray origins") instead of a fixed epsilon.
#include "engine/math.h"

namespace penumbra {

struct Ray {  // 32 bytes
  Vec3 origin;
  float tMin = 0.0f;
  Vec3 direction;  // not necessarily unit length; t is measured in its units
  float tMax = kInfinity;

  PN_HOST_DEVICE Vec3 at(float t) const { return origin + t * direction; }
};

/// Rays with NaN or infinite parts never reach a traversal kernel; the callers
/// that make rays from user input check this first.
PN_HOST_DEVICE inline bool isValid(const Ray& r) {
  return isFinite(r.origin) && isFinite(r.direction) && (r.direction != Vec3(0.0f)) &&
         !std::isnan(r.tMin) && !std::isnan(r.tMax) && r.tMin <= r.tMax;
}

/// Moves p off the surface by its error bound along the geometric normal, on
/// the side that direction w leaves towards, then one ulp further away so the
/// rounding of the offset itself can not bring it back.
PN_HOST_DEVICE inline Vec3 offsetRayOrigin(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& w) {
  const float d = glm::dot(glm::abs(n), pError);
  Vec3 offset = d * n;
  if (glm::dot(w, n) < 0.0f) offset = -offset;
  Vec3 po = p + offset;
  for (int i = 0; i < 3; ++i) {
    if (offset[i] > 0.0f) po[i] = std::nextafter(po[i], kInfinity);
    else if (offset[i] < 0.0f) po[i] = std::nextafter(po[i], -kInfinity);
  }
  return po;
}

}  // namespace penumbra
