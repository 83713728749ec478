#pragma once
// The benchmarks' large mesh: a bumpy height field of 2 n^2 triangles at
// z = -3, filling the view of a camera at the origin looking down -z with a
// 45 degree field of view.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "engine/mesh.h"

namespace penumbra::bench {

inline TriangleMesh bumpyHeightField(int n) {
  TriangleMesh mesh;
  mesh.name = "height field";
  const int v = n + 1;
  mesh.positions.reserve(std::size_t(v) * v + 1);  // + 1: Embree's padding
  for (int j = 0; j < v; ++j)
    for (int i = 0; i < v; ++i) {
      const float x = -1.6f + 3.2f * float(i) / float(n), y = -1.6f + 3.2f * float(j) / float(n);
      mesh.positions.push_back({x, y, -3.0f + 0.15f * std::sin(11.0f * x) * std::cos(7.0f * y)});
    }
  mesh.indices.reserve(std::size_t(n) * n * 6);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = std::uint32_t(j * v + i), b = a + 1, c = a + std::uint32_t(v), d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  return mesh;
}

}  // namespace penumbra::bench
