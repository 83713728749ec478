#pragma once
// Ray/box spans by slabs. Unlike slabs() in bounds.h (a culling test that may
// err outwards) this is the exact solid: a direction component of zero is
// decided by where the origin lies, never by 0 * inf, and each end of the
// span keeps the face it came through for its normal.
#include "engine/shape.h"

namespace penumbra {

namespace detail {

PN_HOST_DEVICE inline Vec3 axisNormal(int axis, float sign) {
  Vec3 n(0.0f);
  n[axis] = sign;
  return n;
}

/// The face of b nearest to p: its axis, and -1 for the lower face or +1 for the upper.
PN_HOST_DEVICE inline int nearestBoxFace(const Box& b, const Vec3& p, float& sign) {
  int best = 0;
  float bestDistance = kInfinity;
  sign = -1.0f;
  for (int axis = 0; axis < 3; ++axis) {
    const float toLower = std::fabs(p[axis] - b.lower[axis]);
    const float toUpper = std::fabs(p[axis] - b.upper[axis]);
    if (toLower < bestDistance) { bestDistance = toLower; best = axis; sign = -1.0f; }
    if (toUpper < bestDistance) { bestDistance = toUpper; best = axis; sign = 1.0f; }
  }
  return best;
}

}  // namespace detail

PN_HOST_DEVICE inline bool intersectSpan(const Box& b, const Ray& ray, SolidSpan& span) {
  float tEnter = -kInfinity, tExit = kInfinity;
  int enterAxis = -1, exitAxis = -1;
  float enterSign = 0.0f, exitSign = 0.0f;
  for (int axis = 0; axis < 3; ++axis) {
    const float o = ray.origin[axis];
    const float d = ray.direction[axis];
    if (d == 0.0f) {
      // Parallel to both faces: inside the slab (its planes included) for all t, or never.
      if (o < b.lower[axis] || o > b.upper[axis]) return false;
      continue;
    }
    // Division, not a reciprocal, so that each slab distance is rounded once more at most.
    float tNear = (b.lower[axis] - o) / d, tFar = (b.upper[axis] - o) / d;
    float nearSign = -1.0f, farSign = 1.0f;
    if (d < 0.0f) {
      const float t = tNear;
      tNear = tFar;
      tFar = t;
      nearSign = 1.0f;
      farSign = -1.0f;
    }
    if (tNear > tEnter) { tEnter = tNear; enterAxis = axis; enterSign = nearSign; }
    if (tFar < tExit) { tExit = tFar; exitAxis = axis; exitSign = farSign; }
  }
  if (enterAxis < 0 || tEnter > tExit) return false;  // enterAxis < 0: a zero direction
  span.enter = {tEnter, detail::axisNormal(enterAxis, enterSign)};
  span.exit = {tExit, detail::axisNormal(exitAxis, exitSign)};
  return true;
}

/// uv on the face hit: the two other axes in cyclic order (x face: (y, z),
/// y face: (z, x), z face: (x, y)), each scaled to [0, 1] across the face.
PN_HOST_DEVICE inline SurfacePoint surfacePoint(const Box& b, const Ray& ray, const SpanPoint& hit) {
  // The face comes from the point, not hit.normal, so flipped (CSG) normals work too.
  const Vec3 p = glm::clamp(ray.at(hit.t), b.lower, b.upper);
  float sign;
  const int axis = detail::nearestBoxFace(b, p, sign);
  SurfacePoint sp;
  sp.p = p;
  sp.p[axis] = sign > 0.0f ? b.upper[axis] : b.lower[axis];
  // The point is snapped onto the face's plane and clamped into the face, so
  // it lies on the surface up to representing it; one rounding is conservative.
  sp.pError = gammaBound(1) * glm::abs(sp.p);
  sp.normal = detail::axisNormal(axis, sign);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  sp.uv = Vec2((sp.p[u] - b.lower[u]) / (b.upper[u] - b.lower[u]), (sp.p[v] - b.lower[v]) / (b.upper[v] - b.lower[v]));
  return sp;
}

PN_HOST_DEVICE inline Bounds3 shapeBounds(const Box& b) { return {b.lower, b.upper}; }

PN_HOST_DEVICE inline float shapeArea(const Box& b) {
  const Vec3 e = b.upper - b.lower;
  return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
}

PN_HOST_DEVICE inline AreaSample sampleShapeArea(const Box& b, Vec2 u) {
  const Vec3 e = b.upper - b.lower;
  const float faceArea[3] = {e.y * e.z, e.z * e.x, e.x * e.y};  // faces normal to x, y, z
  // u.x picks one of the six faces by area and is then reused within it.
  float pick = u.x * 2.0f * (faceArea[0] + faceArea[1] + faceArea[2]);
  int face = 0;
  while (face < 5 && pick >= faceArea[face / 2]) {
    pick -= faceArea[face / 2];
    ++face;
  }
  const int axis = face / 2;
  const float sign = (face % 2 == 0) ? -1.0f : 1.0f;
  const float s = glm::clamp(pick / faceArea[axis], 0.0f, 1.0f);
  const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
  AreaSample as;
  as.p[axis] = sign > 0.0f ? b.upper[axis] : b.lower[axis];
  as.p[ua] = b.lower[ua] + s * e[ua];
  as.p[va] = b.lower[va] + u.y * e[va];
  as.normal = detail::axisNormal(axis, sign);
  as.pdfArea = 1.0f / shapeArea(b);
  return as;
}

PN_HOST_DEVICE inline bool insideShape(const Box& b, const Vec3& p) {
  return p.x >= b.lower.x && p.x <= b.upper.x && p.y >= b.lower.y && p.y <= b.upper.y && p.z >= b.lower.z &&
         p.z <= b.upper.z;
}

}  // namespace penumbra
