#pragma once
// Closed-mesh measures for the polygonal-boolean tests, written apart from
// the code under test: area, enclosed volume (divergence theorem), edge
// manifoldness and a brute-force self-intersection test.
#include <map>
#include <utility>

#include "engine/mesh.h"

namespace penumbra::csg_test {

inline DVec3 vertex(const TriangleMesh& m, std::size_t tri, int corner) {
  return DVec3(m.positions[m.indices[3 * tri + corner]]);
}

inline double meshArea(const TriangleMesh& m) {
  double area = 0.0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    area += 0.5 * glm::length(glm::cross(vertex(m, t, 1) - vertex(m, t, 0), vertex(m, t, 2) - vertex(m, t, 0)));
  return area;
}

/// Sum of signed tetrahedra from the origin: the enclosed volume when closed and outward wound.
inline double meshVolume(const TriangleMesh& m) {
  double volume = 0.0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    volume += glm::dot(vertex(m, t, 0), glm::cross(vertex(m, t, 1), vertex(m, t, 2))) / 6.0;
  return volume;
}

/// Every directed edge appears once and its reverse once: each edge has exactly two faces, consistently wound.
inline bool isClosedAndOriented(const TriangleMesh& m, std::string* why = nullptr) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    for (int c = 0; c < 3; ++c) ++directed[{m.indices[3 * t + c], m.indices[3 * t + (c + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) {
      if (why)
        *why = "edge " + std::to_string(edge.first) + "-" + std::to_string(edge.second) + " used " +
               std::to_string(count) + " times, reversed " +
               std::to_string(reverse == directed.end() ? 0 : reverse->second);
      return false;
    }
  }
  return true;
}

/// Whether segment pq crosses the interior of triangle abc (Moller-Trumbore, with margins).
inline bool segmentPiercesTriangle(const DVec3& p, const DVec3& q, const DVec3& a, const DVec3& b, const DVec3& c) {
  const DVec3 d = q - p, e1 = b - a, e2 = c - a;
  const DVec3 h = glm::cross(d, e2);
  const double det = glm::dot(e1, h);
  if (std::fabs(det) < 1e-14) return false;  // parallel: coplanar overlaps are not what this looks for
  const double inv = 1.0 / det;
  const DVec3 s = p - a;
  const double u = glm::dot(s, h) * inv;
  const DVec3 qv = glm::cross(s, e1);
  const double v = glm::dot(d, qv) * inv;
  const double t = glm::dot(e2, qv) * inv;
  constexpr double m = 1e-6;
  return u > m && v > m && u + v < 1.0 - m && t > m && t < 1.0 - m;
}

/// Pairs of triangles sharing no vertex of which one's edge pierces the other.
inline int selfIntersections(const TriangleMesh& m) {
  int count = 0;
  const std::size_t n = m.triangleCount();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      bool shares = false;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) shares = shares || m.indices[3 * i + a] == m.indices[3 * j + b];
      if (shares) continue;
      for (int e = 0; e < 3; ++e)
        if (segmentPiercesTriangle(vertex(m, i, e), vertex(m, i, (e + 1) % 3), vertex(m, j, 0), vertex(m, j, 1),
                                   vertex(m, j, 2)))
          ++count;
    }
  return count;
}

}  // namespace penumbra::csg_test
