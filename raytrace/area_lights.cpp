#include "raytrace/area_lights.h"

#include <spdlog/spdlog.h>

#include "engine/polygon_triangulate.h"
#include "engine/sampling.h"
#include "engine/shape_intersect.h"

namespace penumbra {

namespace {

/// Power of a one-sided Lambertian emitter, pi L_e A, per channel.
Rgb emittedPower(const Rgb& radiance, float area) { return kPi * area * radiance; }

/// The selection weight of an emitter: its power summed over the channels,
/// so a pure-blue lamp is chosen as often as a grey one of the same power.
float selectionWeight(const Rgb& power) { return power.x + power.y + power.z; }

/// A shape's world area under a transform that may stretch it unevenly: the
/// object area times the mean of the area scale over 4 x 4 stratified points.
/// Exact for rigid and uniformly scaled shapes; for the rest it only sets how
/// often the shape is chosen, which needs no more than rough proportion.
float worldShapeArea(const Shape& shape, const Transform& worldFromObject) {
  const float objectArea = shapeArea(shape);
  if (worldFromObject.isIdentity()) return objectArea;
  float sum = 0.0f;
  for (int i = 0; i < 16; ++i) {
    const AreaSample s = sampleShapeArea(shape, Vec2((float(i % 4) + 0.5f) / 4.0f, (float(i / 4) + 0.5f) / 4.0f));
    sum += worldFromObject.areaScale(glm::normalize(s.normal));
  }
  return objectArea * sum / 16.0f;
}

}  // namespace

void AreaLights::addTriangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& frontNormal,
                             const Rgb& radiance) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const float area = 0.5f * glm::length(glm::cross(e1, e2));
  if (!(area > 0.0f) || !isFinite(frontNormal)) return;  // slivers emit nothing and can not be sampled
  Emitter e;
  e.kind = Kind::Triangle;
  e.radiance = radiance;
  e.p0 = p0;
  e.e1 = e1;
  e.e2 = e2;
  e.n = frontNormal;
  e.area = area;
  e.shape = 0;
  emitters_.push_back(e);
}

AreaLights AreaLights::build(const Scene& scene) {
  AreaLights lights;
  lights.scene_ = &scene;
  const std::vector<Material>& materials = scene.materials;
  auto emissive = [&](MaterialId id) { return id < materials.size() && materials[id].isEmissive(); };

  for (const MeshInstance& mi : scene.meshInstances) {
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
      if (identity) lights.addTriangle(a, b, c, n, materials[id].emission);
      else
        lights.addTriangle(mi.worldFromObject.point(a), mi.worldFromObject.point(b), mi.worldFromObject.point(c), n,
                           materials[id].emission);
    }
  }

  for (const Polygon& polygon : scene.polygons) {
    if (!emissive(polygon.material) || polygon.vertices.size() < 3) continue;
    const Vec3 n = polygon.normal();
    for (const TriangleIndices& tri : triangulatePolygon(polygon.vertices))
      lights.addTriangle(polygon.vertices[tri[0]], polygon.vertices[tri[1]], polygon.vertices[tri[2]], n,
                         materials[polygon.material].emission);
  }

  std::size_t planes = 0;
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const ShapeInstance& s = scene.shapes[i];
    if (!emissive(s.material)) continue;
    if (s.shape.kind == ShapeKind::Plane) {
      ++planes;
      continue;
    }
    Emitter e;
    e.kind = Kind::Shape;
    e.radiance = materials[s.material].emission;
    e.p0 = e.e1 = e.e2 = e.n = Vec3(0.0f);
    e.area = worldShapeArea(s.shape, s.worldFromObject);
    e.shape = std::uint32_t(i);
    if (e.area > 0.0f && std::isfinite(e.area)) lights.emitters_.push_back(e);
  }
  if (planes > 0)
    spdlog::warn("{} emissive plane(s) can not be sampled as area lights (infinite area); they light the scene "
                 "only where rays see them directly",
                 planes);

  std::vector<float> weights;
  weights.reserve(lights.emitters_.size());
  for (const Emitter& e : lights.emitters_) {
    const Rgb power = emittedPower(e.radiance, e.area);
    lights.totalPower_ += power;
    weights.push_back(selectionWeight(power));
  }
  lights.cdf_ = buildCdf(weights);
  lights.totalWeight_ = cdfTotal(weights);
  return lights;
}

bool AreaLights::sample(const Vec3& ref, float uSelect, Vec2 uPoint, AreaLightSample& out) const {
  if (emitters_.empty()) return false;
  const Distribution1DView choice{cdf_.data(), int(emitters_.size()), totalWeight_};
  float selectPdf;
  const int index = choice.sample(uSelect, selectPdf);
  const Emitter& e = emitters_[std::size_t(index)];

  float pdfArea;
  if (e.kind == Kind::Triangle) {
    const Vec3 b = sampleUniformTriangle(uPoint);
    out.p = e.p0 + b.y * e.e1 + b.z * e.e2;
    out.n = e.n;
    pdfArea = 1.0f / e.area;
  } else {
    const ShapeInstance& s = scene_->shapes[e.shape];
    const AreaSample a = sampleShapeArea(s.shape, uPoint);
    const Vec3 objectNormal = glm::normalize(a.normal);
    if (s.worldFromObject.isIdentity()) {
      out.p = a.p;
      out.n = objectNormal;
      pdfArea = a.pdfArea;
    } else {
      // Uniform in object space is not uniform in world space under uneven
      // scaling: the density divides by the local area scale.
      out.p = s.worldFromObject.point(a.p);
      out.n = glm::normalize(s.worldFromObject.normal(objectNormal));
      pdfArea = a.pdfArea / s.worldFromObject.areaScale(objectNormal);
    }
  }

  const Vec3 toRef = ref - out.p;
  const float distanceSquared = glm::dot(toRef, toRef);
  const float cosLight = glm::dot(out.n, toRef) / std::sqrt(distanceSquared);
  if (!(cosLight > 0.0f) || !(pdfArea > 0.0f)) return false;  // the back, or the point itself
  out.radiance = e.radiance;
  out.pdf = selectPdf * pdfArea * distanceSquared / cosLight;
  out.emitter = std::uint32_t(index);
  return std::isfinite(out.pdf) && out.pdf > 0.0f;
}

}  // namespace penumbra
