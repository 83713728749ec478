#pragma once
// Reflection and refraction at a smooth boundary between two dielectrics:
// Snell's law for the transmitted direction, the exact Fresnel equations
// (with their s- and p-polarised parts, for the tests at Brewster's angle),
// Schlick's approximation, and total internal reflection.
//
// Conventions: `d` is the direction the ray travels, `n` the unit normal on
// the side the ray arrives from (dot(d, n) < 0), etaI the index of the medium
// the ray is in and etaT the index of the one it enters. Inline and free of
// the standard library's heap, so that CUDA kernels can include it.
#include "engine/hostdevice.h"
#include "engine/math.h"
#include "engine/settings.h"

namespace penumbra {

/// The mirror direction of d about n.
PN_HOST_DEVICE inline Vec3 reflectDirection(const Vec3& d, const Vec3& n) { return d - 2.0f * glm::dot(d, n) * n; }

/// The refracted direction for unit d arriving against n, by Snell's law
/// etaI sin(theta_i) = etaT sin(theta_t); false on total internal reflection.
PN_HOST_DEVICE inline bool refractDirection(const Vec3& d, const Vec3& n, float etaI, float etaT, Vec3& t) {
  const float eta = etaI / etaT;
  const float cosI = glm::min(-glm::dot(d, n), 1.0f);
  const float sin2T = eta * eta * glm::max(0.0f, 1.0f - cosI * cosI);
  if (sin2T >= 1.0f) return false;
  const float cosT = std::sqrt(1.0f - sin2T);
  t = eta * d + (eta * cosI - cosT) * n;
  return true;
}

/// Power reflectances of the two polarisations.
struct FresnelTerms {
  float rs;  // perpendicular to the plane of incidence
  float rp;  // parallel to it; zero at Brewster's angle
  PN_HOST_DEVICE float reflectance() const { return 0.5f * (rs + rp); }  // unpolarised light
};

/// The exact Fresnel equations for cosI = cos(theta_i) in [0, 1]; both terms
/// are 1 beyond the critical angle asin(etaT / etaI).
PN_HOST_DEVICE inline FresnelTerms fresnelDielectricTerms(float cosI, float etaI, float etaT) {
  cosI = glm::clamp(cosI, 0.0f, 1.0f);
  const float sinI = std::sqrt(glm::max(0.0f, 1.0f - cosI * cosI));
  const float sinT = etaI / etaT * sinI;
  if (sinT >= 1.0f) return {1.0f, 1.0f};
  const float cosT = std::sqrt(glm::max(0.0f, 1.0f - sinT * sinT));
  const float s = (etaI * cosI - etaT * cosT) / (etaI * cosI + etaT * cosT);
  const float p = (etaT * cosI - etaI * cosT) / (etaT * cosI + etaI * cosT);
  return {s * s, p * p};
}

/// Unpolarised reflectance; the transmittance of a lossless boundary is 1 minus it.
PN_HOST_DEVICE inline float fresnelDielectric(float cosI, float etaI, float etaT) {
  return fresnelDielectricTerms(cosI, etaI, etaT).reflectance();
}

/// Schlick's approximation R0 + (1 - R0)(1 - cos)^5. Leaving the denser
/// medium it uses the transmitted angle's cosine, as it must to stay close to
/// the exact curve, and gives 1 past the critical angle.
PN_HOST_DEVICE inline float fresnelSchlick(float cosI, float etaI, float etaT) {
  cosI = glm::clamp(cosI, 0.0f, 1.0f);
  float r0 = (etaI - etaT) / (etaI + etaT);
  r0 *= r0;
  float c = cosI;
  if (etaI > etaT) {
    const float sin2T = (etaI / etaT) * (etaI / etaT) * (1.0f - cosI * cosI);
    if (sin2T >= 1.0f) return 1.0f;
    c = std::sqrt(1.0f - sin2T);
  }
  const float m = 1.0f - c;
  return r0 + (1.0f - r0) * m * m * m * m * m;
}

PN_HOST_DEVICE inline float fresnelReflectance(FresnelMode mode, float cosI, float etaI, float etaT) {
  return mode == FresnelMode::Schlick ? fresnelSchlick(cosI, etaI, etaT) : fresnelDielectric(cosI, etaI, etaT);
}

}  // namespace penumbra
