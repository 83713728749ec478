#pragma once
// Triangle meshes from files (OBJ/MTL, PLY, glTF 2 and the other formats the
// importer reads), merged into one TriangleMesh in the file's own space and
// validated: indices in range, finite vertices, no zero-area triangles.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "engine/diagnostics.h"
#include "engine/mesh.h"

namespace penumbra {

/// A faceMaterials entry for a face whose file material the scene does not
/// define: the referencing object's material applies. importMesh's callers
/// replace it before the mesh reaches a Scene.
inline constexpr std::uint32_t kInstanceMaterial = 0xFFFFFFFFu;

enum class MeshNormals {
  FromFile,  // keep the file's vertex normals (smooth shading) if it has them, else flat
  Generate,  // smooth shading: the file's normals, or ones generated from the faces when it has none
  Flat,      // geometric normals only; the file's normals are dropped
};

struct MeshImportOptions {
  /// Maps a material name in the file to a scene material id; std::nullopt
  /// leaves the face to the instance (kInstanceMaterial). Unset: no face
  /// materials at all.
  std::function<std::optional<std::uint32_t>(const std::string&)> resolveMaterial;
  MeshNormals normals = MeshNormals::FromFile;
  /// How messages name the file (the path as the scene wrote it); defaults to the path.
  std::string displayName;
};

/// Imports every mesh of the file, node transforms applied, as one mesh.
/// faceMaterials is empty when no face's material resolved, else one entry
/// per triangle. Throws InputError at `where` (the scene's reference to the
/// file) naming the file: missing or unreadable, not a mesh, out-of-range
/// indices (with the face), non-finite vertices (with the vertex), no
/// triangles. Zero-area triangles are dropped with one counted warning.
TriangleMesh importMesh(const std::filesystem::path& file, const SourceLocation& where, Diagnostics& diagnostics,
                        const MeshImportOptions& options = {});

}  // namespace penumbra
