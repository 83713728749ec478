#pragma once
// Direct lighting of up to 16 shading points at once, with the shadow rays of
// each light traced as one packet: one ray per point, spot and directional
// light, and `lightSamples` rays towards points on area lights chosen by
// power (soft shadows). Reflection is shading/phong.h's model.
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

/// The fraction of a spot light's axial intensity at cosine cosTheta off its
/// axis: 1 inside the falloff start, a smoothstep down to 0 at the cutoff.
float spotFalloff(const SpotLight& spot, float cosTheta);

/// Adds to radiance[i] the light reflected towards wo at points[i] for every
/// lane with active[i]. Area-light samples draw three numbers per shadow ray
/// from rngs[i]; shadow rays are counted in rays.shadow.
void addDirectLighting16(const RenderContext& context, const ShadingPoint* points, const bool* active, Pcg32* rngs,
                         Rgb* radiance, RayCounters& rays);

}  // namespace penumbra
