#include "raytrace/direct_lighting.h"

#include "raytrace/area_lights.h"
#include "shading/phong.h"

namespace penumbra {

namespace {

/// Shadow rays towards a point stop this fraction short of it, so that the
/// light's own surface (or the point light's position) does not count as a blocker.
constexpr float kShadowEpsilon = 1e-4f;

/// The packet of shadow rays of one light: lanes that would receive light if
/// unblocked carry their ray and the radiance they would add.
struct ShadowPacket {
  Ray rays[16];
  bool trace[16];
  Rgb contribution[16];

  void clear() {
    for (bool& t : trace) t = false;
  }
  /// A shadow ray from the point towards `target` (a point, or with
  /// `towardsPoint` false a direction to infinity).
  void set(int lane, const ShadingPoint& sp, const Vec3& wi, const Vec3& target, bool towardsPoint, const Rgb& c) {
    const Vec3 origin = offsetRayOrigin(sp.p, sp.pError, sp.ng, wi);
    rays[lane] = towardsPoint ? Ray{origin, 0.0f, target - origin, 1.0f - kShadowEpsilon}
                              : Ray{origin, 0.0f, wi, kInfinity};
    contribution[lane] = c;
    trace[lane] = true;
  }
  void resolve(const EmbreeScene& embree, Rgb* radiance, RayCounters& counters) {
    int count = 0;
    for (bool t : trace) count += t ? 1 : 0;
    if (count == 0) return;
    bool blocked[16];
    embree.occluded16(rays, trace, blocked);
    counters.shadow += std::uint64_t(count);
    for (int i = 0; i < 16; ++i)
      if (trace[i] && !blocked[i]) radiance[i] += contribution[i];
  }
};

/// f cos(theta) for light arriving along wi, or zero when wi is below either
/// normal (light from behind the surface, or grazing past a shading normal).
Rgb reflected(const ShadingPoint& sp, const Vec3& wi) {
  const float cosShading = glm::dot(sp.n, wi);
  if (cosShading <= 0.0f || glm::dot(sp.ng, wi) <= 0.0f) return Rgb(0.0f);
  return phongBrdf(*sp.material, sp.n, sp.wo, wi) * cosShading;
}

}  // namespace

float spotFalloff(const SpotLight& spot, float cosTheta) {
  if (cosTheta >= spot.cosFalloffStart) return 1.0f;
  if (cosTheta <= spot.cosCutoff) return 0.0f;
  const float t = (cosTheta - spot.cosCutoff) / (spot.cosFalloffStart - spot.cosCutoff);
  return t * t * (3.0f - 2.0f * t);
}

void addDirectLighting16(const RenderContext& context, const ShadingPoint* points, const bool* active, Pcg32* rngs,
                         Rgb* radiance, RayCounters& rays) {
  const EmbreeScene& embree = *context.embree;
  const Lights& lights = context.scene->lights;
  ShadowPacket packet;

  for (const PointLight& light : lights.points) {
    packet.clear();
    for (int i = 0; i < 16; ++i) {
      if (!active[i]) continue;
      const Vec3 toLight = light.position - points[i].p;
      const float d2 = glm::dot(toLight, toLight);
      const Vec3 wi = toLight / std::sqrt(d2);
      const Rgb c = reflected(points[i], wi) * light.intensity / d2;
      if (maxComponent(c) > 0.0f) packet.set(i, points[i], wi, light.position, true, c);
    }
    packet.resolve(embree, radiance, rays);
  }

  for (const SpotLight& light : lights.spots) {
    packet.clear();
    for (int i = 0; i < 16; ++i) {
      if (!active[i]) continue;
      const Vec3 toLight = light.position - points[i].p;
      const float d2 = glm::dot(toLight, toLight);
      const Vec3 wi = toLight / std::sqrt(d2);
      const float falloff = spotFalloff(light, glm::dot(light.direction, -wi));
      if (falloff <= 0.0f) continue;
      const Rgb c = reflected(points[i], wi) * light.intensity * (falloff / d2);
      if (maxComponent(c) > 0.0f) packet.set(i, points[i], wi, light.position, true, c);
    }
    packet.resolve(embree, radiance, rays);
  }

  for (const DirectionalLight& light : lights.directionals) {
    packet.clear();
    const Vec3 wi = -light.direction;
    for (int i = 0; i < 16; ++i) {
      if (!active[i]) continue;
      const Rgb c = reflected(points[i], wi) * light.irradiance;
      if (maxComponent(c) > 0.0f) packet.set(i, points[i], wi, Vec3(0.0f), false, c);
    }
    packet.resolve(embree, radiance, rays);
  }

  const AreaLights& areaLights = *context.areaLights;
  const int samples = context.settings.lightSamples;
  if (areaLights.empty() || samples <= 0) return;
  const float perSample = 1.0f / float(samples);
  for (int k = 0; k < samples; ++k) {
    packet.clear();
    for (int i = 0; i < 16; ++i) {
      if (!active[i]) continue;
      const float uSelect = rngs[i].nextFloat();
      const float ux = rngs[i].nextFloat();
      const float uy = rngs[i].nextFloat();
      AreaLightSample ls;
      if (!areaLights.sample(points[i].p, uSelect, Vec2(ux, uy), ls)) continue;
      const Vec3 wi = glm::normalize(ls.p - points[i].p);
      const Rgb c = reflected(points[i], wi) * ls.radiance * (perSample / ls.pdf);
      if (maxComponent(c) > 0.0f) packet.set(i, points[i], wi, ls.p, true, c);
    }
    packet.resolve(embree, radiance, rays);
  }
}

}  // namespace penumbra
