#include "engine/scene.h"

#include "engine/shape_intersect.h"

namespace penumbra {

double Polygon::area() const {
  DVec3 sum(0.0);
  for (std::size_t i = 1; i + 1 < vertices.size(); ++i)
    sum += glm::cross(DVec3(vertices[i] - vertices[0]), DVec3(vertices[i + 1] - vertices[0]));
  return 0.5 * glm::length(sum);
}

std::optional<MaterialId> Scene::findMaterial(const std::string& name) const {
  for (std::size_t i = 0; i < materialNames.size(); ++i)
    if (materialNames[i] == name) return MaterialId(i);
  return std::nullopt;
}

MaterialId Scene::addMaterial(const std::string& name, const Material& m) {
  materials.push_back(m);
  materialNames.push_back(name);
  return MaterialId(materials.size() - 1);
}

Bounds3 Scene::bounds() const {
  Bounds3 b;
  for (const MeshInstance& mi : meshInstances) b.extend(mi.worldFromObject.bounds(meshes[mi.mesh].bounds()));
  for (const Polygon& p : polygons)
    for (const Vec3& v : p.vertices) b.extend(v);
  for (const ShapeInstance& s : shapes) {
    if (s.shape.kind == ShapeKind::Plane) continue;  // unbounded; it would swallow the rest
    b.extend(s.worldFromObject.bounds(shapeBounds(s.shape)));
  }
  for (const CsgTree& tree : csgs) {
    Bounds3 box = csgTreeBounds(tree);
    // A half-space in a union leaves the tree unbounded; like a plane it
    // would swallow the rest, so only its bounded leaves' part counts.
    if (!isFinite(box.lower) || !isFinite(box.upper)) box = box.intersect(csgFiniteLeafBounds(tree));
    if (!box.empty()) b.extend(box);
  }
  return b;
}

std::size_t Scene::uniqueTriangleCount() const {
  std::size_t n = 0;
  for (const TriangleMesh& m : meshes) n += m.triangleCount();
  for (const Polygon& p : polygons) n += p.vertices.size() - 2;
  return n;
}

std::size_t Scene::instancedTriangleCount() const {
  std::size_t n = 0;
  for (const MeshInstance& mi : meshInstances) n += meshes[mi.mesh].triangleCount();
  for (const Polygon& p : polygons) n += p.vertices.size() - 2;
  return n;
}

bool Scene::hasEmitters() const {
  for (const Material& m : materials)
    if (m.isEmissive()) return true;
  return false;
}

}  // namespace penumbra
