#pragma once
// Area lights: every piece of geometry whose material emits. Emissive mesh
// and polygon triangles and emissive analytic shapes each become one emitter;
// an emitter is chosen in proportion to its emitted power and a point on it
// uniformly by area, and the sample's density is returned per solid angle at
// the point being lit. Triangles and polygons emit from their front face only
// (the design's rule); solids emit outwards.
//
// The gathering and the sampling are shading/area_light_emitters.h's and
// shading/area_light_sampling.h's, which the GPU renderer shares.
#include <cstddef>
#include <cstdint>
#include <unordered_map>

#include "engine/scene.h"
#include "raytrace/embree_scene.h"
#include "shading/area_light_emitters.h"
#include "shading/area_light_sampling.h"

namespace penumbra {

class AreaLights {
 public:
  AreaLights() = default;
  /// Emissive infinite planes can not be sampled by area; they are skipped with a warning.
  static AreaLights build(const Scene& scene);

  bool empty() const { return set_.emitters.empty(); }
  std::size_t size() const { return set_.emitters.size(); }
  /// Emitters that are triangles (of meshes and polygons); the rest are analytic shapes.
  std::size_t triangleCount() const;
  /// Emitted power summed over the emitters, W per channel (pi L_e A for each one-sided emitter).
  Rgb totalPower() const { return set_.totalPower; }
  /// A point on an emitter as seen from `ref`: uSelect picks the emitter,
  /// uPoint the point on it. False when the point faces away from ref or the
  /// density is zero; then the sample contributes nothing.
  bool sample(const Vec3& ref, float uSelect, Vec2 uPoint, AreaLightSample& out) const;
  /// The solid-angle density with which sample(ref, ...) picks the point of
  /// hit `h`; 0 where h is not on an emitter (or on its back).
  float pdf(const SurfaceHit& h, const Vec3& ref) const;

 private:
  EmitterShape shapeAt(std::uint32_t i) const;

  const Scene* scene_ = nullptr;
  AreaEmitterSet set_;
  std::unordered_map<std::uint64_t, std::uint32_t> emitterOfSurface_;  // surfaceKey -> emitter
};

}  // namespace penumbra
