#pragma once
// Floating-point error bounds carried through transforms, so that a hit point
// found in object space keeps a conservative bound in world space
// (pbrt-v4, "Transforming points with error").
#include "engine/transform.h"

namespace penumbra {

/// Transforms p, whose error is bounded by pError per axis, and returns the
/// bound on the transformed point's error in `outError`: the rounding of the
/// matrix product (gamma(3)) plus the old error carried through |M|.
PN_HOST_DEVICE inline Vec3 transformPointWithError(const Transform& t, const Vec3& p, const Vec3& pError,
                                                   Vec3& outError) {
  const Mat4& m = t.m;
  for (int row = 0; row < 3; ++row) {
    const float rounding = std::fabs(m[0][row] * p.x) + std::fabs(m[1][row] * p.y) +
                           std::fabs(m[2][row] * p.z) + std::fabs(m[3][row]);
    const float carried = std::fabs(m[0][row]) * pError.x + std::fabs(m[1][row]) * pError.y +
                          std::fabs(m[2][row]) * pError.z;
    outError[row] = (gammaBound(3) + 1.0f) * carried + gammaBound(3) * rounding;
  }
  return t.point(p);
}

}  // namespace penumbra
