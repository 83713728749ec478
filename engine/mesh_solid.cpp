#include "engine/mesh_solid.h"

#include <algorithm>
#include <map>
#include <tuple>
#include <utility>

#include <fmt/format.h>

namespace penumbra {

namespace {

std::string pointText(const Vec3& p) { return fmt::format("({:g}, {:g}, {:g})", p.x, p.y, p.z); }

/// Vertex ids where positions repeat collapsed onto the first with that position.
std::vector<std::uint32_t> weldedIds(const TriangleMesh& mesh) {
  std::map<std::tuple<float, float, float>, std::uint32_t> first;
  std::vector<std::uint32_t> ids(mesh.positions.size());
  for (std::uint32_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    ids[i] = first.emplace(std::make_tuple(p.x, p.y, p.z), i).first->second;
  }
  return ids;
}

}  // namespace

std::string closedMeshProblem(const TriangleMesh& mesh) {
  if (mesh.triangleCount() == 0) return "the mesh has no triangles, so it bounds no solid";
  const std::vector<std::uint32_t> id = weldedIds(mesh);
  // Per undirected edge (low id, high id): how often it is run low->high and high->low.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> runs;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = id[mesh.indices[3 * t + k]], b = id[mesh.indices[3 * t + (k + 1) % 3]];
      if (a == b) continue;  // a degenerate triangle's collapsed edge
      auto& r = runs[{std::min(a, b), std::max(a, b)}];
      (a < b ? r.first : r.second) += 1;
    }
  for (const auto& [edge, r] : runs) {
    const std::string where = fmt::format("the edge from {} to {}", pointText(mesh.positions[edge.first]),
                                          pointText(mesh.positions[edge.second]));
    const int faces = r.first + r.second;
    if (faces != 2)
      return fmt::format("{} belongs to {} triangle{}; a closed mesh has exactly 2 on every edge ({})", where, faces,
                         faces == 1 ? "" : "s", faces < 2 ? "the mesh has a hole there" : "it is non-manifold there");
    if (r.first != 1)
      return fmt::format("{} is run the same way by both of its triangles, so the two face opposite ways "
                         "(inconsistent orientation); wind every triangle counter-clockwise seen from outside",
                         where);
  }
  return {};
}

double signedVolume(const TriangleMesh& mesh) {
  double six = 0.0;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const DVec3 a(mesh.positions[mesh.indices[3 * t]]), b(mesh.positions[mesh.indices[3 * t + 1]]),
        c(mesh.positions[mesh.indices[3 * t + 2]]);
    six += glm::dot(a, glm::cross(b, c));
  }
  return six / 6.0;
}

void reverseWinding(TriangleMesh& mesh) {
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
  for (Vec3& n : mesh.normals) n = -n;
}

}  // namespace penumbra
