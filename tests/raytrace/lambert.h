#pragma once
// Closed-form irradiance for the raytrace tests, independent of the code
// under test.
#include <cmath>
#include <vector>

#include "engine/math.h"

namespace penumbra::test {

/// Irradiance at x (unit normal n) from a polygon of uniform radiance L that
/// lies wholly above x's tangent plane and faces it: Lambert's formula
/// E = L / 2 sum_i theta_i (n . gamma_i), with theta_i the angle the edge
/// (v_i, v_i+1) subtends at x and gamma_i the unit normal of the plane through
/// x and that edge. Computed in double.
inline double lambertIrradiance(const std::vector<Vec3>& polygon, Vec3 x, Vec3 n, double radiance) {
  double sum = 0.0;
  const DVec3 dn(n);
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const DVec3 a = glm::normalize(DVec3(polygon[i]) - DVec3(x));
    const DVec3 b = glm::normalize(DVec3(polygon[(i + 1) % polygon.size()]) - DVec3(x));
    const double theta = std::acos(glm::clamp(glm::dot(a, b), -1.0, 1.0));
    sum += theta * glm::dot(dn, glm::normalize(glm::cross(a, b)));
  }
  return 0.5 * radiance * std::fabs(sum);
}

}  // namespace penumbra::test
