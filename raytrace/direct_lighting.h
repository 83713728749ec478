#pragma once
// Direct lighting of up to 16 shading points at once, with the shadow rays of
// each light traced as one packet: one ray per point, spot and directional
// light, and `lightSamples` rays towards points on area lights chosen by
// power (soft shadows). The sampling is shading/light_sampling.h's, shared
// with the GPU; reflection is shading/phong.h's model.
#include <functional>

#include "engine/rng.h"
#include "raytrace/embree_scene.h"
#include "raytrace/integrator.h"

namespace penumbra {

/// A hit prepared for shading, oriented towards the viewer: surfaces are lit
/// on whichever side the ray arrived from.
struct ShadingPoint {
  Vec3 p, pError;
  Vec3 ng;  // unit geometric normal on the viewer's side
  Vec3 n;   // unit shading normal on the viewer's side
  Vec3 wo;  // unit, towards where the ray came from
  const Material* material;
};

inline ShadingPoint makeShadingPoint(const SurfaceHit& hit, const Ray& ray, const Material& material) {
  const float side = hit.frontFace ? 1.0f : -1.0f;
  return {hit.p, hit.pError, side * hit.ng, side * hit.ns, -glm::normalize(ray.direction), &material};
}

/// The visibility policy for shadow rays that hit something: the share of
/// the light that still arrives through what is in the way (Whitted's
/// transparent shadows), given the shadow ray and its target as
/// shading/light_sampling.h's shadowRay takes them. Empty: blocked is dark.
using BlockedShadowLight = std::function<Rgb(const Ray& shadow, const Vec3& target, bool towardsPoint)>;

/// Adds to radiance[i] the light reflected towards wo at points[i] for every
/// lane with active[i], light by light in shading/light_sampling.h's slot
/// order. Area-light samples draw three numbers per shadow ray from rngs[i];
/// shadow rays are counted in rays.shadow.
void addDirectLighting16(const RenderContext& context, const ShadingPoint* points, const bool* active, Pcg32* rngs,
                         Rgb* radiance, RayCounters& rays, const BlockedShadowLight& throughBlocker = {});

}  // namespace penumbra
