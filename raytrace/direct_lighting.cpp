#include "raytrace/direct_lighting.h"

#include "raytrace/area_lights.h"
#include "shading/light_sampling.h"
#include "shading/phong.h"

namespace penumbra {

namespace {

/// The packet of shadow rays of one light slot: lanes that would receive
/// light if unblocked carry their ray and the radiance they would add.
struct ShadowPacket {
  Ray rays[16];
  Vec3 targets[16];
  bool trace[16] = {};
  Rgb contribution[16];
  bool towardsPoint = true;  // one light slot: the same for every lane

  void set(int lane, const ShadingPoint& sp, const LightContribution& c) {
    if (!worthTracing(c)) return;
    const Vec3 origin = offsetRayOrigin(sp.p, sp.pError, sp.ng, c.wi);
    rays[lane] = shadowRay(origin, c.target, c.towardsPoint);
    targets[lane] = c.target;
    towardsPoint = c.towardsPoint;
    contribution[lane] = c.contribution;
    trace[lane] = true;
  }
  void resolve(const EmbreeScene& embree, Rgb* radiance, RayCounters& counters,
               const BlockedShadowLight& throughBlocker) const {
    int count = 0;
    for (bool t : trace) count += t ? 1 : 0;
    if (count == 0) return;
    bool blocked[16];
    embree.occluded16(rays, trace, blocked);
    counters.shadow += std::uint64_t(count);
    for (int i = 0; i < 16; ++i) {
      if (!trace[i]) continue;
      if (!blocked[i]) radiance[i] += contribution[i];
      else if (throughBlocker) radiance[i] += contribution[i] * throughBlocker(rays[i], targets[i], towardsPoint);
    }
  }
};

}  // namespace

void addDirectLighting16(const RenderContext& context, const ShadingPoint* points, const bool* active, Pcg32* rngs,
                         Rgb* radiance, RayCounters& rays, const BlockedShadowLight& throughBlocker) {
  const EmbreeScene& embree = *context.embree;
  const Lights& lights = context.scene->lights;
  const DeltaLightView delta{lights.points.data(),          lights.spots.data(),
                             lights.directionals.data(),    std::uint32_t(lights.points.size()),
                             std::uint32_t(lights.spots.size()), std::uint32_t(lights.directionals.size())};
  const auto reflectedAt = [](const ShadingPoint& sp) {
    return [&sp](const Vec3& wi) { return reflectedLight(*sp.material, sp.n, sp.ng, sp.wo, wi); };
  };

  for (std::uint32_t k = 0; k < delta.count(); ++k) {
    ShadowPacket packet;
    for (int i = 0; i < 16; ++i)
      if (active[i]) packet.set(i, points[i], sampleDeltaLight(delta, k, points[i].p, reflectedAt(points[i])));
    packet.resolve(embree, radiance, rays, throughBlocker);
  }

  const AreaLights& areaLights = *context.areaLights;
  const int samples = context.settings.lightSamples;
  if (areaLights.empty() || samples <= 0) return;
  const auto sampleArea = [&areaLights](const Vec3& p, float uSelect, Vec2 uPoint, AreaLightSample& out) {
    return areaLights.sample(p, uSelect, uPoint, out);
  };
  for (int k = 0; k < samples; ++k) {
    ShadowPacket packet;
    for (int i = 0; i < 16; ++i) {
      if (!active[i]) continue;
      const float uSelect = rngs[i].nextFloat();
      const float ux = rngs[i].nextFloat();
      const float uy = rngs[i].nextFloat();
      packet.set(i, points[i],
                 sampleAreaLightSlot(sampleArea, points[i].p, uSelect, Vec2(ux, uy), samples, reflectedAt(points[i])));
    }
    packet.resolve(embree, radiance, rays, throughBlocker);
  }
}

}  // namespace penumbra
