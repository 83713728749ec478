#include "engine/scene_references.h"

#include <fmt/format.h>

namespace penumbra {

namespace {

std::string meshLabel(const TriangleMesh& mesh, std::size_t index) {
  return mesh.name.empty() ? fmt::format("mesh {}", index) : fmt::format("mesh \"{}\"", mesh.name);
}

Status checkMesh(const TriangleMesh& mesh, std::size_t index, std::size_t materialCount) {
  const std::string label = meshLabel(mesh, index);
  if (mesh.indices.size() % 3 != 0)
    return Error{fmt::format("{} has {} indices; a triangle mesh needs a multiple of three", label,
                             mesh.indices.size())};
  for (std::uint32_t v : mesh.indices)
    if (v >= mesh.vertexCount())
      return Error{fmt::format("{} has a vertex index {} but only {} vertices", label, v, mesh.vertexCount())};
  if (!mesh.faceMaterials.empty()) {
    if (mesh.faceMaterials.size() != mesh.triangleCount())
      return Error{fmt::format("{} has {} face materials for {} triangles", label, mesh.faceMaterials.size(),
                               mesh.triangleCount())};
    for (std::uint32_t id : mesh.faceMaterials)
      if (id >= materialCount) return Error{fmt::format("{} names material {} of {}", label, id, materialCount)};
  }
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
    return Error{fmt::format("{} has {} normals for {} vertices", label, mesh.normals.size(), mesh.positions.size())};
  if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size())
    return Error{fmt::format("{} has {} uvs for {} vertices", label, mesh.uvs.size(), mesh.positions.size())};
  return {};
}

}  // namespace

Status checkSceneReferences(const Scene& scene) {
  const std::size_t materials = scene.materials.size();
  for (const MeshInstance& mi : scene.meshInstances) {
    if (mi.mesh >= scene.meshes.size())
      return Error{fmt::format("mesh instance \"{}\" names mesh {} of {}", mi.name, mi.mesh, scene.meshes.size())};
    if (mi.material >= materials)
      return Error{fmt::format("mesh instance \"{}\" names material {} of {}", mi.name, mi.material, materials)};
  }
  for (std::size_t m = 0; m < scene.meshes.size(); ++m)
    if (Status s = checkMesh(scene.meshes[m], m, materials); !s) return s;
  for (const Polygon& polygon : scene.polygons)
    if (polygon.material >= materials)
      return Error{fmt::format("polygon \"{}\" names material {} of {}", polygon.name, polygon.material, materials)};
  for (const ShapeInstance& s : scene.shapes)
    if (s.material >= materials)
      return Error{fmt::format("shape \"{}\" names material {} of {}", s.name, s.material, materials)};
  for (const CsgTree& tree : scene.csgs)
    for (const CsgNode& node : tree.nodes)
      if (node.material && *node.material >= materials)
        return Error{fmt::format("CSG object \"{}\" names material {} of {}", tree.name, *node.material, materials)};
  return {};
}

}  // namespace penumbra
