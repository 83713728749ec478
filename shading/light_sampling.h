#pragma once
// Light sampling, written once for every integrator of both back ends
// (raycast, Whitted, path and the hybrid on the CPU, the GPU wavefront
// stage), as pbrt-v4 writes SampleLd once: a shaded point sees its lights in one fixed order of
// slots, one per point, spot and directional light and then one per
// area-light sample, and each slot gives the light's unshadowed contribution
// f cos(theta) L / pdf with the shadow ray that decides whether it arrives.
// How that ray is traced (a packet of 16, a GPU queue) and whether a blocked
// ray still passes light through glass (transparent shadows) are the caller's
// visibility policy. Header-only and PN_HOST_DEVICE.
#include <cmath>
#include <cstdint>

#include "engine/hostdevice.h"
#include "engine/light.h"
#include "engine/math.h"
#include "engine/ray.h"
#include "shading/area_light_sampling.h"

namespace penumbra {

/// Shadow rays towards a point stop this fraction short of it, so that the
/// light's own surface (or the point light's position) is not its own blocker.
inline constexpr float kShadowRayEpsilon = 1e-4f;

/// The shadow ray from origin towards a point (target, stopping
/// kShadowRayEpsilon short of it) or along a direction to a distant light (target).
PN_HOST_DEVICE inline Ray shadowRay(const Vec3& origin, const Vec3& target, bool towardsPoint) {
  return towardsPoint ? Ray{origin, 0.0f, target - origin, 1.0f - kShadowRayEpsilon}
                      : Ray{origin, 0.0f, target, kInfinity};
}

/// The delta lights in flat arrays behind raw pointers (host or device memory).
struct DeltaLightView {
  const PointLight* points = nullptr;
  const SpotLight* spots = nullptr;
  const DirectionalLight* directionals = nullptr;
  std::uint32_t pointCount = 0, spotCount = 0, directionalCount = 0;

  PN_HOST_DEVICE std::uint32_t count() const { return pointCount + spotCount + directionalCount; }
};

/// What one light slot gives a shaded point before visibility. A zero (or
/// NaN) contribution means there is nothing to trace.
struct LightContribution {
  Vec3 wi;            // unit, towards the light
  Vec3 target;        // the point aimed at, or wi for a distant light (shadowRay's target)
  bool towardsPoint;  // target is a point
  Rgb contribution;   // f cos(theta) L / pdf
  float pdf;          // per unit solid angle, for MIS; 0 for a delta light, which no other strategy can find
};

/// Whether a contribution is worth a shadow ray: positive in some channel (NaN is not).
PN_HOST_DEVICE inline bool worthTracing(const LightContribution& c) { return maxComponent(c.contribution) > 0.0f; }

/// The fraction of a spot light's axial intensity at cosine cosTheta off its
/// axis: 1 inside the falloff start, a smoothstep down to 0 at the cutoff.
PN_HOST_DEVICE inline float spotFalloff(const SpotLight& spot, float cosTheta) {
  if (cosTheta >= spot.cosFalloffStart) return 1.0f;
  if (cosTheta <= spot.cosCutoff) return 0.0f;
  const float t = (cosTheta - spot.cosCutoff) / (spot.cosFalloffStart - spot.cosCutoff);
  return t * t * (3.0f - 2.0f * t);
}

/// Delta light k (0 <= k < lights.count(): points, then spots, then
/// directionals) at p; reflected(wi) is the surface's f cos(theta).
template <class Reflected>
PN_HOST_DEVICE inline LightContribution sampleDeltaLight(const DeltaLightView& lights, std::uint32_t k, const Vec3& p,
                                                         const Reflected& reflected) {
  if (k < lights.pointCount) {
    const PointLight& light = lights.points[k];
    const Vec3 toLight = light.position - p;
    const float d2 = glm::dot(toLight, toLight);
    const Vec3 wi = toLight / std::sqrt(d2);
    return {wi, light.position, true, reflected(wi) * light.intensity / d2, 0.0f};
  }
  k -= lights.pointCount;
  if (k < lights.spotCount) {
    const SpotLight& light = lights.spots[k];
    const Vec3 toLight = light.position - p;
    const float d2 = glm::dot(toLight, toLight);
    const Vec3 wi = toLight / std::sqrt(d2);
    const float falloff = spotFalloff(light, glm::dot(light.direction, -wi));
    if (falloff <= 0.0f) return {wi, light.position, true, Rgb(0.0f), 0.0f};
    return {wi, light.position, true, reflected(wi) * light.intensity * (falloff / d2), 0.0f};
  }
  const DirectionalLight& light = lights.directionals[k - lights.spotCount];
  const Vec3 wi = -light.direction;
  return {wi, wi, false, reflected(wi) * light.irradiance, 0.0f};
}

/// One of `samples` area-light samples at p, drawn with uSelect and uPoint
/// by sampleArea(p, uSelect, uPoint, AreaLightSample&) (the caller's
/// sampleAreaEmitters over its own shape table).
template <class SampleArea, class Reflected>
PN_HOST_DEVICE inline LightContribution sampleAreaLightSlot(const SampleArea& sampleArea, const Vec3& p, float uSelect,
                                                            Vec2 uPoint, int samples, const Reflected& reflected) {
  AreaLightSample ls;
  if (!sampleArea(p, uSelect, uPoint, ls)) return {Vec3(0.0f), p, true, Rgb(0.0f), 0.0f};
  const Vec3 wi = glm::normalize(ls.p - p);
  const float perSample = 1.0f / float(samples);
  return {wi, ls.p, true, reflected(wi) * ls.radiance * (perSample / ls.pdf), ls.pdf};
}

}  // namespace penumbra
