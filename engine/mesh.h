#pragma once
// Indexed triangle meshes, stored once however many nodes reference them.
// Embree reads the position and index arrays in place (shared buffers), so
// they are kept in the layouts Embree wants.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/bounds.h"

namespace penumbra {

struct TriangleMesh {
  std::string name;               // the file it came from, or the object's name
  std::vector<Vec3> positions;    // capacity() > size(): Embree's 16-byte loads read 4 bytes past the last vertex
  std::vector<std::uint32_t> indices;  // three per triangle, counter-clockwise seen from the front
  std::vector<Vec3> normals;      // per vertex, empty when the file has none
  std::vector<Vec2> uvs;          // per vertex, empty when the file has none
  /// Per triangle, an index into Scene::materials; empty means "the instance's material".
  std::vector<std::uint32_t> faceMaterials;
  /// Interpolate vertex normals (Phong shading) or use flat geometric normals.
  bool smoothShading = true;

  std::size_t triangleCount() const { return indices.size() / 3; }
  std::size_t vertexCount() const { return positions.size(); }
  Bounds3 bounds() const;
  /// Makes the padding guarantee above hold after the arrays were filled.
  void padForEmbree() { positions.reserve(positions.size() + 1); }
  std::size_t memoryBytes() const;
};

}  // namespace penumbra
