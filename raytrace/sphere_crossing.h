#pragma once
// The ray parameter of a ray's first sphere crossing, and nothing else: what
// the shapes' user geometry needs per candidate (occlusion needs no more, and
// a hit's shading record is recomputed from its point): the roots of
// engine/sphere_intersect.h's intersectSpan without its two unit normals, so
// t comes out in the same bits (tests/raytrace/sphere_crossing_test.cpp).
#include "engine/sphere_intersect.h"

namespace penumbra {

/// The first root of the sphere's equation with ray.tMin < t < ray.tMax, as
/// engine/shape_intersect.h's closestHit picks it: the entry when in range,
/// else the exit (a ray starting inside). False when neither is.
inline bool firstSphereCrossing(const Sphere& s, const Ray& ray, float& t) {
  SphereRoots r;
  if (!sphereRoots(s, ray, r)) return false;
  if (ray.tMin < r.t0 && r.t0 < ray.tMax) {
    t = r.t0;
    return true;
  }
  if (ray.tMin < r.t1 && r.t1 < ray.tMax) {
    t = r.t1;
    return true;
  }
  return false;
}

}  // namespace penumbra
