#pragma once
// Capped frusta of arbitrary axis: the cone, and the cylinder as the frustum
// of equal radii. The solid is the slab 0 <= z <= height along the axis
// intersected with the double cone |p_perp| <= |r(z)|; inside the slab r(z)
// >= 0, so the slab keeps only the nappe that belongs to the frustum.
#include "engine/sampling.h"
#include "engine/shape.h"

namespace penumbra {

namespace detail {

struct Frustum {  // 36 bytes
  Vec3 base;
  Vec3 axis;  // unit, base -> top
  float height;
  float baseRadius;
  float topRadius;

  /// dr/dz, so that the radius at axial coordinate z is baseRadius + slope() * z.
  PN_HOST_DEVICE float slope() const { return (topRadius - baseRadius) / height; }
  PN_HOST_DEVICE float slantHeight() const {
    const float dr = topRadius - baseRadius;
    return std::sqrt(height * height + dr * dr);
  }
};

PN_HOST_DEVICE inline Frustum makeFrustum(const Vec3& base, const Vec3& top, float baseRadius, float topRadius) {
  const Vec3 along = top - base;
  const float height = glm::length(along);
  return {base, along / height, height, baseRadius, topRadius};
}

/// a*b - c*d with the rounding of c*d recovered by an fma (Kahan), so that
/// b^2 - a c stays accurate when its terms nearly cancel.
PN_HOST_DEVICE inline float differenceOfProducts(float a, float b, float c, float d) {
  const float cd = c * d;
  const float roundingOfCd = std::fma(-c, d, cd);
  return std::fma(a, b, -cd) + roundingOfCd;
}

/// The set A t^2 + 2 B t + C <= 0 as at most two closed intervals; returns how many.
PN_HOST_DEVICE inline int solveQuadricInside(float a, float b, float c, Interval pieces[2]) {
  if (a == 0.0f) {
    if (b == 0.0f) {
      if (c > 0.0f) return 0;
      pieces[0] = Interval::everything();
      return 1;
    }
    const float t = -c / (2.0f * b);
    pieces[0] = b > 0.0f ? Interval(-kInfinity, t) : Interval(t, kInfinity);
    return 1;
  }
  const float disc = differenceOfProducts(b, b, a, c);
  if (disc < 0.0f) {
    if (a > 0.0f) return 0;
    pieces[0] = Interval::everything();  // a line through the apex, up to rounding
    return 1;
  }
  const float q = -(b + std::copysign(std::sqrt(disc), b));
  float t0 = 0.0f, t1 = 0.0f;  // q = 0: both roots are 0
  if (q != 0.0f) {
    t0 = c / q;
    t1 = q / a;
  }
  if (t0 > t1) {
    const float t = t0;
    t0 = t1;
    t1 = t;
  }
  if (a > 0.0f) {
    pieces[0] = Interval(t0, t1);
    return 1;
  }
  pieces[0] = Interval(-kInfinity, t0);
  pieces[1] = Interval(t1, kInfinity);
  return 2;
}

/// A unit vector perpendicular to the axis, towards `radial` when it has a direction.
PN_HOST_DEVICE inline Vec3 radialDirection(const Frustum& fr, const Vec3& radial) {
  const float len = glm::length(radial);
  if (len > 0.0f) return radial / len;
  Vec3 tangent, bitangent;
  orthonormalBasis(fr.axis, tangent, bitangent);
  return tangent;
}

/// The outward normal of the side along radial direction u: the slanted
/// line (0, r0)-(H, r1) of the (z, rho) half-plane turned outwards.
PN_HOST_DEVICE inline Vec3 sideNormal(const Frustum& fr, const Vec3& u) {
  return glm::normalize(fr.height * u - (fr.topRadius - fr.baseRadius) * fr.axis);
}

PN_HOST_DEVICE inline bool intersectSpan(const Frustum& fr, const Ray& ray, SolidSpan& span) {
  const Vec3& d = ray.direction;
  // Solve from the ray's point nearest the middle of the axis: there the
  // quadric's coefficients have the frustum's scale, not the origin's.
  const Vec3 middle = fr.base + (0.5f * fr.height) * fr.axis;
  const float tShift = glm::dot(middle - ray.origin, d) / glm::dot(d, d);
  const Vec3 rel = (ray.origin + tShift * d) - fr.base;
  const float oz = glm::dot(rel, fr.axis), dz = glm::dot(d, fr.axis);
  const Vec3 oPerp = rel - oz * fr.axis, dPerp = d - dz * fr.axis;
  const float k = fr.slope();
  const float oRadius = fr.baseRadius + k * oz;  // signed: negative on the other nappe
  const float dPerpLength = glm::length(dPerp), kdz = std::fabs(k * dz);
  const float oPerpLength = glm::length(oPerp);
  // |oPerp + t dPerp|^2 = (oRadius + t k dz)^2, with the squares differenced as products of sums.
  const float a = (dPerpLength - kdz) * (dPerpLength + kdz);
  const float b = glm::dot(oPerp, dPerp) - k * dz * oRadius;
  const float c = (oPerpLength - oRadius) * (oPerpLength + oRadius);

  Interval caps = Interval::everything();
  Vec3 capEnterNormal = -fr.axis, capExitNormal = fr.axis;
  if (dz == 0.0f) {
    if (oz < 0.0f || oz > fr.height) return false;
  } else {
    const float tBase = -oz / dz, tTop = (fr.height - oz) / dz;
    if (dz > 0.0f) {
      caps = Interval(tBase, tTop);
    } else {
      caps = Interval(tTop, tBase);
      capEnterNormal = fr.axis;
      capExitNormal = -fr.axis;
    }
  }

  Interval pieces[2];
  const int count = solveQuadricInside(a, b, c, pieces);
  int chosen = -1;
  Interval inside;
  // At most one piece can meet the slab in more than a point (the solid is
  // convex); rounding near an apex can graze the other, so keep the longer.
  for (int i = 0; i < count; ++i) {
    const Interval clipped = pieces[i].intersect(caps);
    if (!clipped.empty() && (chosen < 0 || clipped.size() > inside.size())) {
      chosen = i;
      inside = clipped;
    }
  }
  if (chosen < 0) return false;
  const Interval side = pieces[chosen];
  span.enter.t = tShift + inside.lo;
  span.exit.t = tShift + inside.hi;
  span.enter.normal = side.lo > caps.lo ? sideNormal(fr, radialDirection(fr, oPerp + side.lo * dPerp)) : capEnterNormal;
  span.exit.normal = side.hi < caps.hi ? sideNormal(fr, radialDirection(fr, oPerp + side.hi * dPerp)) : capExitNormal;
  return true;
}

/// The nearest point of the surface to p (the side or a cap, whichever is
/// closer), its normal and uv = (phi / 2pi, z / height) on the side and
/// (phi / 2pi, rho / capRadius) on the caps, phi around the axis from the
/// tangent of orthonormalBasis(axis).
PN_HOST_DEVICE inline SurfacePoint surfacePoint(const Frustum& fr, const Vec3& p) {
  const Vec3 v = p - fr.base;
  const float z = glm::dot(v, fr.axis);
  const Vec3 u = radialDirection(fr, v - z * fr.axis);
  const float rho = glm::length(v - z * fr.axis);
  const float dr = fr.topRadius - fr.baseRadius;
  const float slant = fr.slantHeight();
  const float sideDistance = std::fabs((rho - fr.baseRadius) * fr.height - z * dr) / slant;
  const float baseDistance = std::fabs(z), topDistance = std::fabs(z - fr.height);

  float zOnSurface, rhoOnSurface;
  SurfacePoint sp;
  if (sideDistance <= baseDistance && sideDistance <= topDistance) {
    // Orthogonal projection onto the slanted segment.
    const float along = glm::clamp((z * fr.height + (rho - fr.baseRadius) * dr) / slant, 0.0f, slant);
    zOnSurface = along * (fr.height / slant);
    rhoOnSurface = dr == 0.0f ? fr.baseRadius : fr.baseRadius + along * (dr / slant);
    sp.normal = sideNormal(fr, u);
    sp.uv.y = zOnSurface / fr.height;
  } else {
    const bool top = topDistance < baseDistance;
    const float capRadius = top ? fr.topRadius : fr.baseRadius;
    zOnSurface = top ? fr.height : 0.0f;
    rhoOnSurface = glm::min(rho, capRadius);
    sp.normal = top ? fr.axis : -fr.axis;
    sp.uv.y = capRadius > 0.0f ? rhoOnSurface / capRadius : 0.0f;
  }
  sp.p = fr.base + zOnSurface * fr.axis + rhoOnSurface * u;
  // Rounding in the frame (v, z, the radial direction, the final sum) and the
  // axis' own direction and length errors, each a few ulps of these lengths.
  const float frameScale = std::fabs(zOnSurface) + rhoOnSurface + glm::length(v) + glm::max(fr.baseRadius, fr.topRadius);
  sp.pError = gammaBound(12) * (glm::abs(fr.base) + Vec3(frameScale)) + gammaBound(2) * glm::abs(sp.p);

  Vec3 tangent, bitangent;
  orthonormalBasis(fr.axis, tangent, bitangent);
  float phi = std::atan2(glm::dot(u, bitangent), glm::dot(u, tangent));
  if (phi < 0.0f) phi += 2.0f * kPi;
  sp.uv.x = phi * (0.5f * kInvPi);
  return sp;
}

PN_HOST_DEVICE inline Bounds3 frustumBounds(const Vec3& base, const Vec3& top, float baseRadius, float topRadius) {
  // A disc of radius r and unit normal a spans r sqrt(1 - a_i^2) along axis i;
  // 1 - a_i^2 is formed from the other two components so it never cancels.
  const Vec3 along = top - base;
  const Vec3 sq = along * along;
  const float total = sq.x + sq.y + sq.z;
  const Vec3 reach(std::sqrt((sq.y + sq.z) / total), std::sqrt((sq.z + sq.x) / total),
                   std::sqrt((sq.x + sq.y) / total));
  const Vec3 baseReach = (baseRadius * (1.0f + gammaBound(4))) * reach;
  const Vec3 topReach = (topRadius * (1.0f + gammaBound(4))) * reach;
  Bounds3 b(base - baseReach, base + baseReach);
  b.extend(Bounds3(top - topReach, top + topReach));
  b.lower -= gammaBound(1) * glm::abs(b.lower);
  b.upper += gammaBound(1) * glm::abs(b.upper);
  return b;
}

PN_HOST_DEVICE inline float frustumArea(const Frustum& fr) {
  const float r0 = fr.baseRadius, r1 = fr.topRadius;
  return kPi * ((r0 + r1) * fr.slantHeight() + r0 * r0 + r1 * r1);
}

PN_HOST_DEVICE inline AreaSample sampleFrustumArea(const Frustum& fr, Vec2 u) {
  const float r0 = fr.baseRadius, r1 = fr.topRadius;
  const float sideArea = kPi * (r0 + r1) * fr.slantHeight();
  const float baseArea = kPi * r0 * r0, topArea = kPi * r1 * r1;
  const float total = sideArea + baseArea + topArea;
  Vec3 tangent, bitangent;
  orthonormalBasis(fr.axis, tangent, bitangent);
  AreaSample as;
  as.pdfArea = 1.0f / total;
  // u.x picks the side or a cap by area and is then rescaled for reuse within it.
  float pick = u.x * total;
  if (pick < sideArea || (baseArea == 0.0f && topArea == 0.0f)) {
    const float s = glm::clamp(pick / sideArea, 0.0f, 1.0f);
    // Area grows with the radius, so invert the radius' CDF: r^2 = lerp(r0^2, r1^2, s);
    // the fraction of the height follows without cancelling as s (r0 + r1) / (r + r0).
    const float r = std::sqrt((1.0f - s) * r0 * r0 + s * r1 * r1);
    const float heightFraction = r + r0 > 0.0f ? s * (r0 + r1) / (r + r0) : s;
    const float phi = 2.0f * kPi * u.y;
    const Vec3 radial = std::cos(phi) * tangent + std::sin(phi) * bitangent;
    as.p = fr.base + (heightFraction * fr.height) * fr.axis + r * radial;
    as.normal = sideNormal(fr, radial);
    return as;
  }
  pick -= sideArea;
  const bool top = pick >= baseArea;
  if (top) pick -= baseArea;
  const float capArea = top ? topArea : baseArea;
  const Vec2 disk = sampleUniformDiskConcentric(Vec2(glm::clamp(pick / capArea, 0.0f, 0x1.fffffep-1f), u.y));
  const float capRadius = top ? r1 : r0;
  as.p = (top ? fr.base + fr.height * fr.axis : fr.base) + capRadius * (disk.x * tangent + disk.y * bitangent);
  as.normal = top ? fr.axis : -fr.axis;
  return as;
}

PN_HOST_DEVICE inline bool insideFrustum(const Frustum& fr, const Vec3& p) {
  const Vec3 v = p - fr.base;
  const float z = glm::dot(v, fr.axis);
  if (z < 0.0f || z > fr.height) return false;
  const Vec3 radial = v - z * fr.axis;
  const float r = fr.baseRadius + fr.slope() * z;
  return glm::dot(radial, radial) <= r * r;
}

}  // namespace detail

PN_HOST_DEVICE inline bool intersectSpan(const Cone& c, const Ray& ray, SolidSpan& span) {
  return detail::intersectSpan(detail::makeFrustum(c.base, c.top, c.baseRadius, c.topRadius), ray, span);
}

PN_HOST_DEVICE inline SurfacePoint surfacePoint(const Cone& c, const Ray& ray, const SpanPoint& hit) {
  return detail::surfacePoint(detail::makeFrustum(c.base, c.top, c.baseRadius, c.topRadius), ray.at(hit.t));
}

PN_HOST_DEVICE inline Bounds3 shapeBounds(const Cone& c) {
  return detail::frustumBounds(c.base, c.top, c.baseRadius, c.topRadius);
}

PN_HOST_DEVICE inline float shapeArea(const Cone& c) {
  return detail::frustumArea(detail::makeFrustum(c.base, c.top, c.baseRadius, c.topRadius));
}

PN_HOST_DEVICE inline AreaSample sampleShapeArea(const Cone& c, Vec2 u) {
  return detail::sampleFrustumArea(detail::makeFrustum(c.base, c.top, c.baseRadius, c.topRadius), u);
}

PN_HOST_DEVICE inline bool insideShape(const Cone& c, const Vec3& p) {
  return detail::insideFrustum(detail::makeFrustum(c.base, c.top, c.baseRadius, c.topRadius), p);
}

}  // namespace penumbra
