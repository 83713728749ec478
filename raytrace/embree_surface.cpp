// Shading records of triangle hits, resolved after tracing from the hit's ids
// and barycentrics. The analytic shapes' records are in embree_shapes.cpp.
#include "engine/float_error.h"
#include "engine/texture.h"
#include "raytrace/embree_scene.h"

namespace penumbra {

namespace {

/// The point at barycentrics (b0, b1, b2) and its error bound, pbrt-v4's
/// gamma(7) bound for barycentric interpolation of the vertices.
Vec3 interpolatePoint(const Vec3& p0, const Vec3& p1, const Vec3& p2, float b0, float b1, float b2, Vec3& error) {
  error = gammaBound(7) * (glm::abs(b0 * p0) + glm::abs(b1 * p1) + glm::abs(b2 * p2));
  return b0 * p0 + b1 * p1 + b2 * p2;
}

/// A unit normal, or the direction facing the ray when the triangle is too thin to have one.
Vec3 unitOr(const Vec3& n, const Vec3& rayDirection) {
  const float len = glm::length(n);
  return len > 0.0f && std::isfinite(len) ? n / len : -glm::normalize(rayDirection);
}

}  // namespace

SurfaceHit EmbreeScene::surface(const Ray& ray, const RayHit& hit) const {
  const std::uint32_t topId = hit.instId != RayHit::kNone ? hit.instId : hit.geomId;
  const TopGeometry& top = topGeometries_[topId];
  switch (top.kind) {
    case SurfaceKind::Mesh: return meshSurface(ray, hit, top.meshInstance);
    case SurfaceKind::Polygon: return polygonSurface(ray, hit);
    case SurfaceKind::Shape: return shapeSurface(ray, hit);
    case SurfaceKind::Csg: return csgSurface(ray, hit);
  }
  return {};
}

SurfaceHit EmbreeScene::meshSurface(const Ray& ray, const RayHit& hit, std::uint32_t instance) const {
  const MeshInstance& mi = scene_->meshInstances[instance];
  const TriangleMesh& mesh = scene_->meshes[mi.mesh];
  const std::uint32_t tri = hit.primId;
  const std::uint32_t i0 = mesh.indices[3 * tri], i1 = mesh.indices[3 * tri + 1], i2 = mesh.indices[3 * tri + 2];
  const Vec3& p0 = mesh.positions[i0];
  const Vec3& p1 = mesh.positions[i1];
  const Vec3& p2 = mesh.positions[i2];
  // Embree's u, v weigh vertices 1 and 2; rounding can push their sum past one.
  const float b1 = hit.u, b2 = hit.v, b0 = std::max(0.0f, 1.0f - b1 - b2);

  SurfaceHit s;
  Vec3 objectError;
  const Vec3 objectPoint = interpolatePoint(p0, p1, p2, b0, b1, b2, objectError);
  const Transform& w = mi.worldFromObject;
  const bool identity = w.isIdentity();
  const Vec3 objectNormal = glm::cross(p1 - p0, p2 - p0);
  if (identity) {
    s.p = objectPoint;
    s.pError = objectError;
    s.ng = unitOr(objectNormal, ray.direction);
  } else {
    s.p = transformPointWithError(w, objectPoint, objectError, s.pError);
    // Through the normal map M^-T rather than the cross product of world
    // edges: a mirroring transform must not turn the front face around.
    s.ng = unitOr(w.normal(objectNormal), ray.direction);
  }

  s.ns = s.ng;
  if (mesh.smoothShading && !mesh.normals.empty()) {
    const Vec3 n = b0 * mesh.normals[i0] + b1 * mesh.normals[i1] + b2 * mesh.normals[i2];
    const Vec3 world = identity ? n : w.normal(n);
    const float len = glm::length(world);
    if (len > 0.0f && std::isfinite(len)) {
      s.ns = world / len;
      // Vertex normals that disagree with the winding are the file's mistake;
      // the winding decides the front, so the shading normal follows it.
      if (glm::dot(s.ns, s.ng) < 0.0f) s.ns = -s.ns;
    }
  }
  s.uv = mesh.uvs.empty() ? Vec2(b1, b2) : b0 * mesh.uvs[i0] + b1 * mesh.uvs[i1] + b2 * mesh.uvs[i2];
  s.t = hit.t;
  s.material = mesh.faceMaterials.empty() ? mi.material : mesh.faceMaterials[tri];
  s.frontFace = glm::dot(ray.direction, s.ng) < 0.0f;
  s.kind = SurfaceKind::Mesh;
  s.object = instance;
  s.primitive = tri;
  return s;
}

SurfaceHit EmbreeScene::polygonSurface(const Ray& ray, const RayHit& hit) const {
  const std::uint32_t tri = hit.primId;
  const std::uint32_t polygon = polygonOfTriangle_[tri];
  const Vec3& p0 = polygonPositions_[polygonIndices_[3 * tri]];
  const Vec3& p1 = polygonPositions_[polygonIndices_[3 * tri + 1]];
  const Vec3& p2 = polygonPositions_[polygonIndices_[3 * tri + 2]];
  const float b1 = hit.u, b2 = hit.v, b0 = std::max(0.0f, 1.0f - b1 - b2);

  SurfaceHit s;
  s.p = interpolatePoint(p0, p1, p2, b0, b1, b2, s.pError);
  // The polygon's own normal, not its triangle's: the design defines the
  // front of a polygon by its first three vertices, whatever the triangulation.
  s.ng = polygonNormals_[polygon];
  s.ns = s.ng;
  s.material = scene_->polygons[polygon].material;
  // Only image textures read uv (checkers use the point): the projection is spent on those alone.
  s.uv = scene_->materials[s.material].diffuseTexture >= 0 ? polygonUv(scene_->polygons[polygon].vertices, s.p)
                                                           : Vec2(0.0f);
  s.t = hit.t;
  s.frontFace = glm::dot(ray.direction, s.ng) < 0.0f;
  s.kind = SurfaceKind::Polygon;
  s.object = polygon;
  s.primitive = tri - polygonFirstTriangle_[polygon];
  return s;
}

}  // namespace penumbra
