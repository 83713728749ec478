#pragma once
// Trees shared by the csg tests, with the closed forms they are checked against.
#include <cmath>

#include "csg/csg_solid.h"

namespace penumbra::csg_test {

inline constexpr double kPiD = 3.14159265358979323846;

/// Two unit spheres, centres 1.5 apart along x: the lens between them spans x in [0.5, 1].
inline constexpr float kSeparation = 1.5f;

/// The volume of the lens where two spheres of radius r, centres d apart, overlap.
inline double lensVolume(double r, double d) { return kPiD * (4.0 * r + d) * (2.0 * r - d) * (2.0 * r - d) / 12.0; }
inline double sphereVolume(double r) { return 4.0 / 3.0 * kPiD * r * r * r; }

inline CsgTree twoSpheres(CsgOp op, MaterialId first = 0, MaterialId second = 1) {
  CsgTree t;
  t.name = "two spheres";
  t.addOperation(op, {t.addShape(Sphere{Vec3(0.0f), 1.0f}, {}, first),
                      t.addShape(Sphere{Vec3(kSeparation, 0.0f, 0.0f), 1.0f}, {}, second)});
  return t;
}

inline CsgSolid compiled(const CsgTree& t) {
  Result<CsgSolid> r = compileCsg(t);
  if (!r) return {};
  return std::move(r).value();
}

}  // namespace penumbra::csg_test
