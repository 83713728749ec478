#pragma once
// The rules of Whitted's ray tree, written once for raytrace/whitted.cpp and
// the GPU wavefront stages (cuda/wavefront_stages.h) so that both grow the
// same trees and cast the same shadows: the children a hit spawns, the
// shadow ray towards a light, and the walk of a blocked shadow ray through
// the transmissive surfaces in its way (transparent shadows). The tracing is
// the caller's (Embree on the CPU, the wavefront BVH on the GPU), handed in
// as a callable. Header-only and PN_HOST_DEVICE, free of the standard
// library's heap.
#include <cmath>
#include <cstdint>

#include "engine/hostdevice.h"
#include "engine/material.h"
#include "engine/math.h"
#include "engine/ray.h"
#include "shading/dielectric.h"
#include "shading/media_stack.h"
#include "shading/light_sampling.h"
#include "shading/phong.h"

namespace penumbra {

/// Adaptive sampling takes at most this many rounds of spp samples per pixel.
inline constexpr int kWhittedAdaptiveRounds = 4;
/// The deepest tree either walker holds; deeper max_depth settings are clamped to it.
inline constexpr int kWhittedMaxTreeDepth = 62;
/// Surfaces a transparent shadow ray crosses before it gives up and counts as blocked.
inline constexpr int kMaxShadowCrossings = 16;

/// What the rules read of a hit (EmbreeScene's SurfaceHit has these fields too).
struct TreeSurface {
  Vec3 p, pError;
  Vec3 ng;  // unit geometric normal, the front side
  Vec3 ns;  // unit shading normal, in ng's hemisphere
  std::uint32_t material;
  bool frontFace;
};

/// Beer-Lambert transmittance over `distance` through absorption sigma.
PN_HOST_DEVICE inline Rgb beerLambert(const Rgb& sigma, float distance) {
  return Rgb(std::exp(-sigma.x * distance), std::exp(-sigma.y * distance), std::exp(-sigma.z * distance));
}

/// The children of a hit of a ray travelling along `direction` with
/// throughput `weight` inside `media`: for a transmissive material the
/// refracted ray (unless it is totally reflected), then the reflected ray
/// for a mirror or a dielectric's Fresnel reflection. Each is handed to
/// push(refracted, ray, weight, media), which decides whether it is traced.
template <class Push>
PN_HOST_DEVICE inline void spawnWhittedChildren(const TreeSurface& h, const Material& m, const Vec3& direction,
                                                const Rgb& weight, const MediaStack& media, FresnelMode fresnel,
                                                Push&& push) {
  const float side = h.frontFace ? 1.0f : -1.0f;
  const Vec3 n_s = side * h.ns, n_g = side * h.ng;  // on the viewer's side, as makeShadingPoint orients them
  const Vec3 d = glm::normalize(direction);
  const Vec3 ngFront = h.ng;  // offsetRayOrigin chooses the side from the direction
  Rgb reflectWeight = weight * m.mirror;
  if (m.hasTransmission()) {
    const bool entering = h.frontFace;
    const float etaI = media.iorHere(m.ior, entering);
    const float etaT = media.iorBeyond(h.material, m.ior, entering);
    const float cosI = glm::clamp(-glm::dot(d, n_s), 0.0f, 1.0f);
    Vec3 t;
    float f = 1.0f;
    if (refractDirection(d, n_s, etaI, etaT, t)) {
      f = fresnelReflectance(fresnel, cosI, etaI, etaT);
      MediaStack inside = media;
      inside.cross(Medium{h.material, m.ior, m.absorption}, entering);
      const Vec3 origin = offsetRayOrigin(h.p, h.pError, ngFront, t);
      push(true, Ray{origin, 0.0f, t, kInfinity}, weight * m.transmission * (1.0f - f), inside);
    }
    reflectWeight += weight * f;
  }
  if (maxComponent(reflectWeight) > 0.0f) {
    Vec3 r = reflectDirection(d, n_s);
    if (glm::dot(r, n_g) <= 0.0f) r = reflectDirection(d, n_g);  // a shading normal tipped it under the surface
    const Vec3 origin = offsetRayOrigin(h.p, h.pError, ngFront, r);
    push(false, Ray{origin, 0.0f, r, kInfinity}, reflectWeight, media);
  }
}

/// The fraction of light that crosses a shadow ray already known to be
/// blocked (see shadowRay for origin, target and towardsPoint), walking its
/// crossings: closest(ray, hit) traces ray and fills hit, false when it hits
/// nothing. Each crossing is taken between the material and vacuum (shadow
/// rays keep no media stack); an opaque surface blocks it all.
template <class Closest>
PN_HOST_DEVICE inline Rgb transparentShadow(Vec3 origin, const Vec3& target, bool towardsPoint,
                                            const Material* materials, FresnelMode fresnel, Closest&& closest) {
  Rgb t(1.0f);
  Vec3 entry(0.0f);
  for (int crossing = 0; crossing < kMaxShadowCrossings; ++crossing) {
    const Ray ray = shadowRay(origin, target, towardsPoint);
    TreeSurface h;
    if (!closest(ray, h)) return t;
    const Material& m = materials[h.material];
    if (!m.hasTransmission()) return Rgb(0.0f);
    const bool entering = h.frontFace;
    const float cosI = std::fabs(glm::dot(glm::normalize(ray.direction), h.ns));
    const float f = entering ? fresnelReflectance(fresnel, cosI, 1.0f, m.ior)
                             : fresnelReflectance(fresnel, cosI, m.ior, 1.0f);
    t *= m.transmission * (1.0f - f);
    if (entering) {
      entry = h.p;
    } else if (maxComponent(m.absorption) > 0.0f) {
      const float distance = crossing > 0 ? glm::length(h.p - entry) : 0.0f;
      t *= beerLambert(m.absorption, distance);
    }
    if (maxComponent(t) <= 0.0f) return t;
    origin = offsetRayOrigin(h.p, h.pError, h.ng, ray.direction);
  }
  return Rgb(0.0f);
}

}  // namespace penumbra
