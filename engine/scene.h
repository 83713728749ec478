#pragma once
// The scene model every back end reads: one Scene feeds the ray tracer, the
// radiosity mesher and the CUDA flattener. The file's scene graph (groups,
// nested transforms) is resolved at load time into instances that each carry
// their full worldFromObject transform; meshes are stored once and referenced
// by index, however many instances use them.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/camera.h"
#include "engine/csg_tree.h"
#include "engine/light.h"
#include "engine/material.h"
#include "engine/mesh.h"
#include "engine/settings.h"
#include "engine/shape.h"
#include "engine/texture.h"
#include "engine/transform.h"

namespace penumbra {

using MaterialId = std::uint32_t;

struct ShapeInstance {
  Shape shape;                // in object space
  Transform worldFromObject;  // identity for shapes given directly in world coordinates
  MaterialId material;
  std::string name;           // for messages and `penumbra info`
};

struct MeshInstance {
  std::uint32_t mesh;  // index into Scene::meshes
  Transform worldFromObject;
  MaterialId material;  // used where the mesh has no faceMaterials
  std::string name;
};

/// A planar polygon (quads are polygons of four), world space, counter-
/// clockwise seen from its front; radiosity treats it as one patch.
struct Polygon {
  std::vector<Vec3> vertices;
  MaterialId material;
  std::string name;

  /// (v1 - v0) x (v2 - v0), normalised: the design's definition of the front.
  Vec3 normal() const { return glm::normalize(glm::cross(vertices[1] - vertices[0], vertices[2] - vertices[0])); }
  double area() const;
};

struct Scene {
  std::filesystem::path sourcePath;  // the scene file, for messages and relative paths
  Camera camera;
  RenderSettings render;
  RadiositySettings radiosity;
  std::vector<Material> materials;
  std::vector<std::string> materialNames;  // parallel to materials
  std::vector<Texture> textures;           // Material::diffuseTexture indexes these; one per image file
  std::vector<TriangleMesh> meshes;
  std::vector<MeshInstance> meshInstances;
  std::vector<ShapeInstance> shapes;
  std::vector<Polygon> polygons;
  std::vector<CsgTree> csgs;
  Lights lights;

  std::optional<MaterialId> findMaterial(const std::string& name) const;
  MaterialId addMaterial(const std::string& name, const Material& m);
  Bounds3 bounds() const;
  /// Triangles the ray tracer will hold: meshes counted once each, polygons triangulated.
  std::size_t uniqueTriangleCount() const;
  /// Triangles as seen by rays: every mesh instance counted.
  std::size_t instancedTriangleCount() const;
  bool hasEmitters() const;
};

}  // namespace penumbra
