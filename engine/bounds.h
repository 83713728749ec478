#pragma once
// Axis-aligned bounding boxes and the ray-slab test.
#include "engine/interval.h"
#include "engine/ray.h"

namespace penumbra {

struct Bounds3 {  // 24 bytes
  Vec3 lower = Vec3(kInfinity);
  Vec3 upper = Vec3(-kInfinity);

  PN_HOST_DEVICE Bounds3() = default;
  PN_HOST_DEVICE Bounds3(const Vec3& a, const Vec3& b) : lower(glm::min(a, b)), upper(glm::max(a, b)) {}

  PN_HOST_DEVICE bool empty() const { return !(lower.x <= upper.x && lower.y <= upper.y && lower.z <= upper.z); }
  PN_HOST_DEVICE void extend(const Vec3& p) { lower = glm::min(lower, p); upper = glm::max(upper, p); }
  PN_HOST_DEVICE void extend(const Bounds3& b) { lower = glm::min(lower, b.lower); upper = glm::max(upper, b.upper); }
  PN_HOST_DEVICE Vec3 diagonal() const { return upper - lower; }
  PN_HOST_DEVICE Vec3 center() const { return 0.5f * (lower + upper); }
  PN_HOST_DEVICE Bounds3 intersect(const Bounds3& b) const {
    Bounds3 r;
    r.lower = glm::max(lower, b.lower);
    r.upper = glm::min(upper, b.upper);
    return r;
  }
  PN_HOST_DEVICE float surfaceArea() const {
    if (empty()) return 0.0f;
    const Vec3 d = diagonal();
    return 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
  }
  /// surfaceArea in double: the float one overflows past extents of about 1e19,
  /// where a BVH builder's SAH would see every split as equally bad.
  PN_HOST_DEVICE double surfaceAreaInDouble() const {
    if (empty()) return 0.0;
    const double dx = double(upper.x) - lower.x, dy = double(upper.y) - lower.y, dz = double(upper.z) - lower.z;
    return 2.0 * (dx * dy + dy * dz + dz * dx);
  }
  PN_HOST_DEVICE bool contains(const Vec3& p) const {
    return p.x >= lower.x && p.x <= upper.x && p.y >= lower.y && p.y <= upper.y && p.z >= lower.z && p.z <= upper.z;
  }
};

/// The parameter range over which a ray is inside the box (empty when it
/// misses). The far bound is widened by 2 gamma(3) so that rounding can not
/// make a grazing ray miss a box it touches (pbrt-v4's conservative slab test).
PN_HOST_DEVICE inline Interval slabs(const Bounds3& b, const Ray& ray) {
  float t0 = ray.tMin, t1 = ray.tMax;
  for (int axis = 0; axis < 3; ++axis) {
    const float inv = 1.0f / ray.direction[axis];
    float tNear = (b.lower[axis] - ray.origin[axis]) * inv;
    float tFar = (b.upper[axis] - ray.origin[axis]) * inv;
    if (tNear > tFar) { const float s = tNear; tNear = tFar; tFar = s; }
    tFar *= 1.0f + 2.0f * gammaBound(3);
    // Written so that NaN slabs (0 * inf, a ray in the slab's plane) keep the old range.
    t0 = tNear > t0 ? tNear : t0;
    t1 = tFar < t1 ? tFar : t1;
    if (t0 > t1) return {};
  }
  return {t0, t1};
}

}  // namespace penumbra
