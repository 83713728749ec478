#pragma once
// Area lights: every piece of geometry whose material emits. Emissive mesh
// and polygon triangles and emissive analytic shapes each become one emitter;
// an emitter is chosen in proportion to its emitted power and a point on it
// uniformly by area, and the sample's density is returned per solid angle at
// the point being lit. Triangles and polygons emit from their front face only
// (the design's rule); solids emit outwards.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/scene.h"

namespace penumbra {

struct AreaLightSample {
  Vec3 p;         // the point on the emitter
  Vec3 n;         // its unit normal, the emitting side
  Rgb radiance;   // L_e leaving p towards the lit point
  float pdf;      // per unit solid angle at the lit point, the emitter's selection included
  std::uint32_t emitter;
};

class AreaLights {
 public:
  AreaLights() = default;
  /// Emissive infinite planes can not be sampled by area; they are skipped with a warning.
  static AreaLights build(const Scene& scene);

  bool empty() const { return emitters_.empty(); }
  std::size_t size() const { return emitters_.size(); }
  /// Emitted power summed over the emitters, W per channel (pi L_e A for each one-sided emitter).
  Rgb totalPower() const { return totalPower_; }
  /// A point on an emitter as seen from `ref`: uSelect picks the emitter,
  /// uPoint the point on it. False when the point faces away from ref or the
  /// density is zero; then the sample contributes nothing.
  bool sample(const Vec3& ref, float uSelect, Vec2 uPoint, AreaLightSample& out) const;

 private:
  enum class Kind : std::uint8_t { Triangle, Shape };
  struct Emitter {
    Kind kind;
    Rgb radiance;
    // Triangles, world space: the first vertex, the two edges from it, the unit front normal, the area.
    Vec3 p0, e1, e2, n;
    float area;
    std::uint32_t shape;  // for Kind::Shape: index into Scene::shapes
  };

  void addTriangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& frontNormal, const Rgb& radiance);

  const Scene* scene_ = nullptr;
  std::vector<Emitter> emitters_;
  std::vector<float> cdf_;  // by emitted power
  float totalWeight_ = 0.0f;
  Rgb totalPower_{0.0f};
};

}  // namespace penumbra
