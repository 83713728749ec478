#include "engine/mesh.h"

namespace penumbra {

Bounds3 TriangleMesh::bounds() const {
  Bounds3 b;
  for (const Vec3& p : positions) b.extend(p);
  return b;
}

std::size_t TriangleMesh::memoryBytes() const {
  return positions.capacity() * sizeof(Vec3) + indices.capacity() * sizeof(std::uint32_t) +
         normals.capacity() * sizeof(Vec3) + uvs.capacity() * sizeof(Vec2) +
         faceMaterials.capacity() * sizeof(std::uint32_t);
}

}  // namespace penumbra
