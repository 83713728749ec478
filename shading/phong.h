#pragma once
// The local reflection model of the ray-casting and Whitted integrators:
// Lambertian diffuse plus energy-normalised Phong specular,
//   f(wo, wi) = rho / pi + k_s (n + 2) / (2 pi) cos^n(alpha),
// alpha the angle between wi and the mirror direction of wo about the normal.
// The (n + 2) / (2 pi) factor makes the specular lobe reflect at most k_s of
// the light arriving along the normal, whatever the exponent.
#include "engine/material.h"

namespace penumbra {

/// wo and wi unit, both on the side the unit normal n points to.
PN_HOST_DEVICE inline Rgb phongBrdf(const Material& m, const Vec3& n, const Vec3& wo, const Vec3& wi) {
  Rgb f = m.diffuse * kInvPi;
  if (m.hasSpecular()) {
    const Vec3 mirror = 2.0f * glm::dot(n, wo) * n - wo;
    const float cosAlpha = glm::dot(mirror, wi);
    if (cosAlpha > 0.0f)
      f += m.specular * ((m.shininess + 2.0f) * (0.5f * kInvPi) * std::pow(cosAlpha, m.shininess));
  }
  return f;
}

/// f cos(theta) for light arriving along wi at a point with normals n
/// (shading) and ng (geometric) on the viewer's side; zero from below either.
PN_HOST_DEVICE inline Rgb reflectedLight(const Material& m, const Vec3& n, const Vec3& ng, const Vec3& wo,
                                         const Vec3& wi) {
  const float cosShading = glm::dot(n, wi);
  if (cosShading <= 0.0f || glm::dot(ng, wi) <= 0.0f) return Rgb(0.0f);
  return phongBrdf(m, n, wo, wi) * cosShading;
}

}  // namespace penumbra
