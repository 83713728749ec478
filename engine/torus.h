#pragma once
// The solid torus, a CSG leaf beside the convex shapes of shape.h: centred on
// the origin, its core circle (radius majorRadius) in the xz-plane around the
// y axis, tube radius minorRadius < majorRadius. A transform places it. It is
// not convex, so a line meets it in up to two spans.
//
// The quartic is solved in double, on a line re-parametrised about the foot
// of the perpendicular from the centre with unit speed, so that its
// coefficients are of the size of the torus whatever the ray's origin and
// speed; polynomialRoots() then isolates every real root.
#include "engine/polynomial_roots.h"
#include "engine/shape.h"

namespace penumbra {

struct Torus {  // 8 bytes
  float majorRadius = 1.0f;
  float minorRadius = 0.25f;
};

namespace detail {

/// (|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + z^2): negative inside the tube.
PN_HOST_DEVICE inline double torusFunction(const Torus& torus, double x, double y, double z) {
  const double bigR2 = double(torus.majorRadius) * torus.majorRadius;
  const double k = x * x + y * y + z * z + bigR2 - double(torus.minorRadius) * torus.minorRadius;
  return k * k - 4.0 * bigR2 * (x * x + z * z);
}

/// The outward normal at (or near) p: away from the nearest point of the core circle.
PN_HOST_DEVICE inline Vec3 torusNormal(const Torus& torus, const Vec3& p) {
  const float rho = std::sqrt(p.x * p.x + p.z * p.z);
  const Vec3 core = rho > 0.0f ? Vec3(p.x, 0.0f, p.z) * (torus.majorRadius / rho) : Vec3(torus.majorRadius, 0, 0);
  const Vec3 away = p - core;
  const float len = glm::length(away);
  return len > 0.0f ? away / len : Vec3(0.0f, 1.0f, 0.0f);
}

}  // namespace detail

/// The ray's spans inside the torus, ascending, not clipped to the ray's
/// extent; returns how many (0, 1 or 2). Normals are outward, in the torus's space.
PN_HOST_DEVICE inline int intersectSpans(const Torus& torus, const Ray& ray, SolidSpan spans[2]) {
  const DVec3 o(ray.origin);
  const double speed = glm::length(DVec3(ray.direction));
  const DVec3 d = DVec3(ray.direction) / speed;
  const double bound = double(torus.majorRadius) + torus.minorRadius;
  const double along = glm::dot(o, d);
  const DVec3 foot = o - along * d;  // the line's point nearest the centre, at distance s = -along
  const double halfChord2 = bound * bound - glm::dot(foot, foot);
  if (halfChord2 <= 0.0) return 0;  // the line misses the bounding sphere
  const double h = std::sqrt(halfChord2);

  // f(foot + u d) as a quartic in u: (u^2 + k)^2 - 4 R^2 (a u^2 + 2 b u + c),
  // using dot(foot, d) = 0.
  const double bigR2 = double(torus.majorRadius) * torus.majorRadius;
  const double k = glm::dot(foot, foot) + bigR2 - double(torus.minorRadius) * torus.minorRadius;
  const double a = d.x * d.x + d.z * d.z, b = foot.x * d.x + foot.z * d.z, c = foot.x * foot.x + foot.z * foot.z;
  const double coefficients[5] = {k * k - 4.0 * bigR2 * c, -8.0 * bigR2 * b, 2.0 * k - 4.0 * bigR2 * a, 0.0, 1.0};
  double roots[4];
  const int rootCount = polynomialRoots<4>(coefficients, -h, h, roots);

  // Spans are the stretches between consecutive roots where f < 0, decided
  // by the sign at their middle, so a tangent (double) root splits nothing.
  int count = 0;
  double enter = 0.0;
  bool inside = false;
  for (int i = 0; i + 1 < rootCount; ++i) {
    const double mid = 0.5 * (roots[i] + roots[i + 1]);
    const DVec3 m = foot + mid * d;
    const bool midInside = detail::torusFunction(torus, m.x, m.y, m.z) < 0.0;
    if (midInside && !inside) enter = roots[i];
    if (!midInside && inside && count < 2) {
      spans[count].enter.t = float((enter - along) / speed);
      spans[count].exit.t = float((roots[i] - along) / speed);
      ++count;
    }
    inside = midInside;
  }
  if (inside && count < 2) {
    spans[count].enter.t = float((enter - along) / speed);
    spans[count].exit.t = float((roots[rootCount - 1] - along) / speed);
    ++count;
  }
  for (int i = 0; i < count; ++i) {
    spans[i].enter.normal = detail::torusNormal(torus, ray.at(spans[i].enter.t));
    spans[i].exit.normal = detail::torusNormal(torus, ray.at(spans[i].exit.t));
  }
  return count;
}

/// The hit reprojected onto the tube; uv = (phi / 2pi around y, psi / 2pi around the tube).
PN_HOST_DEVICE inline SurfacePoint surfacePoint(const Torus& torus, const Ray& ray, const SpanPoint& hit) {
  const Vec3 p = ray.at(hit.t);
  const Vec3 n = detail::torusNormal(torus, p);
  const float rho = std::sqrt(p.x * p.x + p.z * p.z);
  const Vec3 radial = rho > 0.0f ? Vec3(p.x, 0.0f, p.z) / rho : Vec3(1.0f, 0.0f, 0.0f);
  SurfacePoint sp;
  sp.p = torus.majorRadius * radial + torus.minorRadius * n;
  // A handful of roundings in the square root, normalisations and the sum.
  sp.pError = gammaBound(8) * (glm::abs(sp.p) + Vec3(torus.majorRadius + torus.minorRadius));
  sp.normal = n;
  float phi = std::atan2(p.z, p.x);
  if (phi < 0.0f) phi += 2.0f * kPi;
  float psi = std::atan2(n.y, glm::dot(n, radial));
  if (psi < 0.0f) psi += 2.0f * kPi;
  sp.uv = Vec2(phi, psi) * (0.5f * kInvPi);
  return sp;
}

PN_HOST_DEVICE inline Bounds3 shapeBounds(const Torus& torus) {
  const float outer = (torus.majorRadius + torus.minorRadius) * (1.0f + gammaBound(2));
  const float tube = torus.minorRadius * (1.0f + gammaBound(1));
  return {Vec3(-outer, -tube, -outer), Vec3(outer, tube, outer)};
}

/// Point in solid; the boundary counts as inside.
PN_HOST_DEVICE inline bool insideShape(const Torus& torus, const Vec3& p) {
  return detail::torusFunction(torus, p.x, p.y, p.z) <= 0.0;
}

}  // namespace penumbra
