#pragma once
// Closed triangle meshes for the CSG mesh-leaf tests, wound counter-clockwise
// seen from outside, with the closed forms they are checked against.
#include "engine/mesh.h"

namespace penumbra::csg_test {

/// The box [lower, upper] as 12 triangles over 8 shared corners. Each face is
/// split along the diagonal through its centre, so axis-parallel rays through
/// the centre meet the shared edge of two triangles.
inline TriangleMesh meshBox(const Vec3& lower, const Vec3& upper) {
  TriangleMesh m;
  m.name = "mesh box";
  for (int i = 0; i < 8; ++i)
    m.positions.push_back(Vec3((i & 1) ? upper.x : lower.x, (i & 2) ? upper.y : lower.y, (i & 4) ? upper.z : lower.z));
  // Corner i has x from bit 0, y from bit 1, z from bit 2.
  m.indices = {0, 2, 3, 0, 3, 1,   // -z
               4, 5, 7, 4, 7, 6,   // +z
               0, 4, 6, 0, 6, 2,   // -x
               1, 3, 7, 1, 7, 5,   // +x
               0, 1, 5, 0, 5, 4,   // -y
               2, 6, 7, 2, 7, 3};  // +y
  m.padForEmbree();
  return m;
}

/// The octahedron |x| + |y| + |z| <= r: rays along the axes pass through its
/// vertices, where four triangles meet.
inline TriangleMesh meshOctahedron(float r) {
  TriangleMesh m;
  m.name = "octahedron";
  m.positions = {Vec3(r, 0, 0), Vec3(-r, 0, 0), Vec3(0, r, 0), Vec3(0, -r, 0), Vec3(0, 0, r), Vec3(0, 0, -r)};
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        std::uint32_t a = std::uint32_t(sx), b = std::uint32_t(2 + sy), c = std::uint32_t(4 + sz);
        // Counter-clockwise seen from outside when an odd number of the signs are negative flips it.
        if ((sx + sy + sz) % 2 == 1) std::swap(b, c);
        m.indices.insert(m.indices.end(), {a, b, c});
      }
  m.padForEmbree();
  return m;
}

}  // namespace penumbra::csg_test
