#pragma once
// The emitters of a Scene, gathered once for raytrace's AreaLights and the
// GPU wavefront renderer's flattened scene (host code, header-only, in
// shading/ for both back ends). Emissive mesh and polygon triangles and
// emissive analytic shapes each become one emitter, in that order; triangles
// and polygons emit from their front face only (the design's rule), solids
// outwards. Emissive infinite planes can not be sampled by area: they are
// only counted, for the caller to warn about.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/polygon_triangulate.h"
#include "engine/sampling.h"
#include "engine/scene.h"
#include "engine/shape_intersect.h"
#include "shading/area_light_sampling.h"

namespace penumbra {

/// Where an emitter comes from, for finding the emitter a ray has hit: a
/// triangle of a mesh instance or of a polygon's triangulation (in
/// triangulatePolygon's order), or an analytic shape.
enum class EmitterOrigin : std::uint8_t { MeshTriangle, PolygonTriangle, Shape };
struct EmitterSource {
  EmitterOrigin origin;
  std::uint32_t object;     // index into Scene::meshInstances, Scene::polygons or Scene::shapes
  std::uint32_t primitive;  // the triangle; 0 for shapes
};

struct AreaEmitterSet {
  std::vector<AreaEmitter> emitters;
  std::vector<EmitterSource> sources;  // parallel to emitters (host only: the GPU never asks)
  std::vector<float> cdf;  // by emitted power
  float totalWeight = 0.0f;
  Rgb totalPower{0.0f};    // W per channel (pi L_e A for each one-sided emitter)
  std::size_t planes = 0;  // emissive planes left out

  AreaEmitterView view() const { return {emitters.data(), cdf.data(), std::uint32_t(emitters.size()), totalWeight}; }
};

namespace detail {

/// A shape's world area under a transform that may stretch it unevenly: the
/// object area times the mean of the area scale over 4 x 4 stratified points.
/// Exact for rigid and uniformly scaled shapes; for the rest it only sets how
/// often the shape is chosen, which needs no more than rough proportion.
inline float worldShapeArea(const Shape& shape, const Transform& worldFromObject) {
  const float objectArea = shapeArea(shape);
  if (worldFromObject.isIdentity()) return objectArea;
  float sum = 0.0f;
  for (int i = 0; i < 16; ++i) {
    const AreaSample s = sampleShapeArea(shape, Vec2((float(i % 4) + 0.5f) / 4.0f, (float(i / 4) + 0.5f) / 4.0f));
    sum += worldFromObject.areaScale(glm::normalize(s.normal));
  }
  return objectArea * sum / 16.0f;
}

inline void addTriangleEmitter(AreaEmitterSet& set, EmitterSource source, const Vec3& p0, const Vec3& p1,
                               const Vec3& p2, const Vec3& frontNormal, const Rgb& radiance) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const float area = 0.5f * glm::length(glm::cross(e1, e2));
  if (!(area > 0.0f) || !isFinite(frontNormal)) return;  // slivers emit nothing and can not be sampled
  set.emitters.push_back({radiance, p0, e1, e2, frontNormal, area, kTriangleEmitter});
  set.sources.push_back(source);
}

}  // namespace detail

inline AreaEmitterSet gatherAreaEmitters(const Scene& scene) {
  AreaEmitterSet set;
  const std::vector<Material>& materials = scene.materials;
  auto emissive = [&](MaterialId id) { return id < materials.size() && materials[id].isEmissive(); };

  for (std::size_t i = 0; i < scene.meshInstances.size(); ++i) {
    const MeshInstance& mi = scene.meshInstances[i];
    if (mi.mesh >= scene.meshes.size()) continue;
    const TriangleMesh& mesh = scene.meshes[mi.mesh];
    const bool identity = mi.worldFromObject.isIdentity();
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      const MaterialId id = mesh.faceMaterials.empty() ? mi.material : mesh.faceMaterials[t];
      if (!emissive(id)) continue;
      const Vec3& a = mesh.positions[mesh.indices[3 * t]];
      const Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
      const Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
      // The same front normal EmbreeScene::surface reports: the object-space
      // winding's normal through M^-T.
      const Vec3 objectNormal = glm::cross(b - a, c - a);
      const Vec3 n = glm::normalize(identity ? objectNormal : mi.worldFromObject.normal(objectNormal));
      const EmitterSource source{EmitterOrigin::MeshTriangle, std::uint32_t(i), std::uint32_t(t)};
      if (identity) detail::addTriangleEmitter(set, source, a, b, c, n, materials[id].emission);
      else
        detail::addTriangleEmitter(set, source, mi.worldFromObject.point(a), mi.worldFromObject.point(b),
                                   mi.worldFromObject.point(c), n, materials[id].emission);
    }
  }

  for (std::size_t i = 0; i < scene.polygons.size(); ++i) {
    const Polygon& polygon = scene.polygons[i];
    if (!emissive(polygon.material) || polygon.vertices.size() < 3) continue;
    const Vec3 n = polygon.normal();
    std::uint32_t t = 0;
    for (const TriangleIndices& tri : triangulatePolygon(polygon.vertices))
      detail::addTriangleEmitter(set, {EmitterOrigin::PolygonTriangle, std::uint32_t(i), t++}, polygon.vertices[tri[0]],
                                 polygon.vertices[tri[1]], polygon.vertices[tri[2]], n,
                                 materials[polygon.material].emission);
  }

  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const ShapeInstance& s = scene.shapes[i];
    if (!emissive(s.material)) continue;
    if (s.shape.kind == ShapeKind::Plane) {
      ++set.planes;
      continue;
    }
    const AreaEmitter e{materials[s.material].emission, Vec3(0.0f), Vec3(0.0f), Vec3(0.0f), Vec3(0.0f),
                        detail::worldShapeArea(s.shape, s.worldFromObject), std::uint32_t(i)};
    if (!(e.area > 0.0f && std::isfinite(e.area))) continue;
    set.emitters.push_back(e);
    set.sources.push_back({EmitterOrigin::Shape, std::uint32_t(i), 0});
  }

  std::vector<float> weights;
  weights.reserve(set.emitters.size());
  for (const AreaEmitter& e : set.emitters) {
    const Rgb power = emittedPower(e.radiance, e.area);
    set.totalPower += power;
    weights.push_back(selectionWeight(power));
  }
  set.cdf = buildCdf(weights);
  set.totalWeight = cdfTotal(weights);
  return set;
}

}  // namespace penumbra
