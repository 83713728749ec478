#include "engine/scene_loader_meshes.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "engine/mesh_import.h"

namespace penumbra::scene_detail {
namespace {

constexpr std::uint32_t kNoMaterial = 0xFFFFFFFFu;

int smoothKey(const std::optional<bool>& smooth) { return smooth ? (*smooth ? 2 : 1) : 0; }

MeshNormals normalsFor(const std::optional<bool>& smooth) {
  if (!smooth) return MeshNormals::FromFile;
  return *smooth ? MeshNormals::Generate : MeshNormals::Flat;
}

bool hasInstanceFaces(const TriangleMesh& mesh) {
  return std::find(mesh.faceMaterials.begin(), mesh.faceMaterials.end(), kInstanceMaterial) !=
         mesh.faceMaterials.end();
}

// Moves the mesh into world space. A mirroring transform turns
// counter-clockwise into clockwise, so the winding is flipped back to keep
// the front face on the side the transformed normal points to.
void bake(TriangleMesh& mesh, const Transform& worldFromObject) {
  if (worldFromObject.isIdentity()) return;
  for (Vec3& p : mesh.positions) p = worldFromObject.point(p);
  for (Vec3& n : mesh.normals) n = glm::normalize(worldFromObject.normal(n));
  if (glm::determinant(Mat3(worldFromObject.m)) < 0.0f)
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
}

}  // namespace

void MeshLibrary::addTo(Scene& scene, Diagnostics& diagnostics, std::vector<bool>& used) const {
  // One import per (file, smooth): the same file with another normal policy
  // holds different data.
  std::map<std::pair<std::filesystem::path, int>, std::size_t> loadedIndex;
  std::vector<TriangleMesh> loaded;
  std::vector<std::size_t> loadedOf(references_.size());
  for (std::size_t i = 0; i < references_.size(); ++i) {
    const MeshReference& ref = references_[i];
    const auto key = std::make_pair(ref.file, smoothKey(ref.smooth));
    auto it = loadedIndex.find(key);
    if (it == loadedIndex.end()) {
      MeshImportOptions options;
      options.normals = normalsFor(ref.smooth);
      options.displayName = ref.asWritten;
      options.resolveMaterial = [&scene, &used](const std::string& name) -> std::optional<std::uint32_t> {
        const std::optional<MaterialId> id = scene.findMaterial(name);
        if (id) used[*id] = true;
        return id;
      };
      loaded.push_back(importMesh(ref.file, ref.where, diagnostics, options));
      loaded.back().name = ref.asWritten;
      it = loadedIndex.emplace(key, loaded.size() - 1).first;
    }
    loadedOf[i] = it->second;
  }

  // A mesh whose faces partly fall back to the object's material stores
  // that material in its faces, so objects with different materials need
  // different copies; every other mesh is shared whatever the material.
  struct Share {
    std::size_t mesh;
    std::uint32_t material;
    std::vector<std::size_t> references;
  };
  std::vector<Share> shares;
  std::map<std::pair<std::size_t, std::uint32_t>, std::size_t> shareIndex;
  for (std::size_t i = 0; i < references_.size(); ++i) {
    const std::size_t mesh = loadedOf[i];
    const std::uint32_t material = hasInstanceFaces(loaded[mesh]) ? references_[i].material : kNoMaterial;
    const auto [it, inserted] = shareIndex.emplace(std::make_pair(mesh, material), shares.size());
    if (inserted) shares.push_back({mesh, material, {}});
    shares[it->second].references.push_back(i);
  }

  std::vector<std::size_t> sharesLeft(loaded.size(), 0);
  for (const Share& s : shares) ++sharesLeft[s.mesh];
  for (const Share& s : shares) {
    // The last share of a loaded mesh takes it; earlier ones copy.
    TriangleMesh mesh = --sharesLeft[s.mesh] == 0 ? std::move(loaded[s.mesh]) : loaded[s.mesh];
    if (s.material != kNoMaterial)
      std::replace(mesh.faceMaterials.begin(), mesh.faceMaterials.end(), kInstanceMaterial, s.material);
    const bool single = s.references.size() == 1;
    if (single) bake(mesh, references_[s.references.front()].worldFromObject);
    const std::uint32_t meshId = std::uint32_t(scene.meshes.size());
    scene.meshes.push_back(std::move(mesh));
    for (std::size_t r : s.references) {
      const MeshReference& ref = references_[r];
      scene.meshInstances.push_back({meshId, single ? Transform() : ref.worldFromObject, ref.material, ref.name});
    }
  }
  for (TriangleMesh& mesh : scene.meshes) mesh.padForEmbree();
}

}  // namespace penumbra::scene_detail
