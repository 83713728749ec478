#pragma once
// Internal to the scene loader: mesh files referenced by objects, loaded once
// each and turned into Scene::meshes and meshInstances once the whole object
// tree is known (only then is it known how often a file is used).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene.h"

namespace penumbra::scene_detail {

struct MeshReference {
  std::filesystem::path file;  // resolved against the scene's folder, canonical when it exists
  std::string asWritten;       // for messages and TriangleMesh::name
  std::optional<bool> smooth;  // the object's "smooth", if it gave one
  Transform worldFromObject;
  MaterialId material;         // for faces whose file material the scene does not define
  std::string name;
  SourceLocation where;        // the "file" value
};

class MeshLibrary {
 public:
  void add(MeshReference reference) { references_.push_back(std::move(reference)); }

  /// Imports each (file, smooth) pair once. A mesh used by one object gets
  /// that object's transform baked into its vertices and an identity
  /// instance; a mesh used by several is stored once with one instance each.
  /// Marks scene materials that mesh faces pick by name in `used`.
  void addTo(Scene& scene, Diagnostics& diagnostics, std::vector<bool>& used) const;

 private:
  std::vector<MeshReference> references_;
};

}  // namespace penumbra::scene_detail
