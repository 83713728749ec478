#pragma once
// The capped cylinder, solved as the frustum of equal radii (cone_intersect.h):
// with slope 0 the quadric is the plain 2D circle and the caps are the same slab.
#include "engine/cone_intersect.h"

namespace penumbra {

namespace detail {

PN_HOST_DEVICE inline Frustum makeFrustum(const Cylinder& c) { return makeFrustum(c.base, c.top, c.radius, c.radius); }

}  // namespace detail

PN_HOST_DEVICE inline bool intersectSpan(const Cylinder& c, const Ray& ray, SolidSpan& span) {
  return detail::intersectSpan(detail::makeFrustum(c), ray, span);
}

PN_HOST_DEVICE inline SurfacePoint surfacePoint(const Cylinder& c, const Ray& ray, const SpanPoint& hit) {
  return detail::surfacePoint(detail::makeFrustum(c), ray.at(hit.t));
}

PN_HOST_DEVICE inline Bounds3 shapeBounds(const Cylinder& c) {
  return detail::frustumBounds(c.base, c.top, c.radius, c.radius);
}

PN_HOST_DEVICE inline float shapeArea(const Cylinder& c) { return detail::frustumArea(detail::makeFrustum(c)); }

PN_HOST_DEVICE inline AreaSample sampleShapeArea(const Cylinder& c, Vec2 u) {
  return detail::sampleFrustumArea(detail::makeFrustum(c), u);
}

PN_HOST_DEVICE inline bool insideShape(const Cylinder& c, const Vec3& p) {
  return detail::insideFrustum(detail::makeFrustum(c), p);
}

}  // namespace penumbra
