#include "radiosity/mesher.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "engine/polygon_triangulate.h"
#include "radiosity/mesher_solids.h"

namespace penumbra {
namespace {

std::uint32_t countFor(double length, double maxEdge) {
  if (maxEdge <= 0.0 || length <= maxEdge) return 1;
  return std::uint32_t(std::ceil(length / maxEdge - 1e-9));
}

double polygonAreaOf(const std::vector<DVec3>& p) {
  DVec3 sum(0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) sum += glm::cross(p[i] - p[0], p[i + 1] - p[0]);
  return 0.5 * glm::length(sum);
}

DVec3 areaCentroid(const std::vector<DVec3>& p) {
  DVec3 weighted(0.0);
  double total = 0.0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const double a = 0.5 * glm::length(glm::cross(p[i] - p[0], p[i + 1] - p[0]));
    weighted += a * (p[0] + p[i] + p[i + 1]) / 3.0;
    total += a;
  }
  return total > 0.0 ? weighted / total : p[0];
}

bool isConvexQuad(const std::vector<DVec3>& q) {
  const DVec3 n = glm::cross(q[1] - q[0], q[2] - q[0]) + glm::cross(q[2] - q[0], q[3] - q[0]);
  for (int k = 0; k < 4; ++k) {
    const DVec3& a = q[k];
    const DVec3& b = q[(k + 1) % 4];
    const DVec3& c = q[(k + 2) % 4];
    if (glm::dot(glm::cross(b - a, c - b), n) <= 0.0) return false;
  }
  return true;
}

DVec3 bilinear(const std::array<DVec3, 4>& c, double u, double v) {
  return (1 - u) * (1 - v) * c[0] + u * (1 - v) * c[1] + u * v * c[2] + (1 - u) * v * c[3];
}

double largestCornerCell(const std::array<DVec3, 4>& c, const GridCounts& g) {
  const double du = 1.0 / g.nu, dv = 1.0 / g.nv;
  double largest = 0.0;
  for (double u0 : {0.0, 1.0 - du})
    for (double v0 : {0.0, 1.0 - dv}) {
      const std::vector<DVec3> cell{bilinear(c, u0, v0), bilinear(c, u0 + du, v0), bilinear(c, u0 + du, v0 + dv),
                                    bilinear(c, u0, v0 + dv)};
      largest = std::max(largest, polygonAreaOf(cell));
    }
  return largest;
}

/// Appends an element over existing vertices; its normal follows the winding.
void addElement(RadiosityMesh& mesh, std::initializer_list<std::uint32_t> ids, std::uint32_t patch,
                MaterialId material) {
  Element e{};
  e.vertexCount = std::uint32_t(ids.size());
  std::vector<DVec3> corners;
  std::uint32_t k = 0;
  for (std::uint32_t id : ids) {
    e.vertices[k++] = id;
    corners.push_back(mesh.vertices[id]);
  }
  e.patch = patch;
  e.material = material;
  e.area = polygonAreaOf(corners);
  e.centroid = areaCentroid(corners);
  DVec3 n(0.0);
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) n += glm::cross(corners[i] - corners[0], corners[i + 1] - corners[0]);
  e.normal = glm::length(n) > 0.0 ? glm::normalize(n) : DVec3(0.0, 0.0, 1.0);
  mesh.elements.push_back(e);
}

void addQuadGrid(RadiosityMesh& mesh, const std::array<DVec3, 4>& c, std::uint32_t patch, MaterialId material,
                 const MeshingLimits& limits) {
  const GridCounts g = quadGridCounts(c, limits);
  const std::uint32_t base = std::uint32_t(mesh.vertices.size());
  for (std::uint32_t j = 0; j <= g.nv; ++j) {
    const double v = double(j) / g.nv;
    for (std::uint32_t i = 0; i <= g.nu; ++i) {
      const double u = double(i) / g.nu;
      mesh.vertices.push_back(bilinear(c, u, v));
    }
  }
  const auto at = [&](std::uint32_t i, std::uint32_t j) { return base + j * (g.nu + 1) + i; };
  for (std::uint32_t j = 0; j < g.nv; ++j)
    for (std::uint32_t i = 0; i < g.nu; ++i)
      addElement(mesh, {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}, patch, material);
}

/// Triangles over shared corners, each split k x k. Points on a shared edge are
/// computed from the edge's lower-numbered corner, so both triangles produce
/// the same vertex (bit for bit) and it is stored once.
class TriangleGridBuilder {
 public:
  TriangleGridBuilder(RadiosityMesh& mesh, const std::vector<DVec3>& corners, std::uint32_t k)
      : mesh_(mesh), corners_(corners), k_(k) {}

  void add(const TriangleIndices& t, std::uint32_t patch, MaterialId material) {
    std::vector<std::uint32_t> ids;
    const auto id = [&](std::uint32_t a, std::uint32_t b) { return ids[index(a, b)]; };
    for (std::uint32_t b = 0; b <= k_; ++b)
      for (std::uint32_t a = 0; a + b <= k_; ++a) ids.push_back(vertex(t, a, b));
    for (std::uint32_t b = 0; b < k_; ++b)
      for (std::uint32_t a = 0; a + b < k_; ++a) {
        addElement(mesh_, {id(a, b), id(a + 1, b), id(a, b + 1)}, patch, material);
        if (a + b + 1 < k_) addElement(mesh_, {id(a + 1, b), id(a + 1, b + 1), id(a, b + 1)}, patch, material);
      }
  }

 private:
  std::size_t index(std::uint32_t a, std::uint32_t b) const {
    // Row b starts after rows 0..b-1, which hold k+1, k, ..., k-b+2 points.
    return std::size_t(b) * (k_ + 1) - std::size_t(b) * (b - 1) / 2 + a;
  }

  std::uint32_t edgePoint(std::uint32_t from, std::uint32_t to, std::uint32_t step) {
    if (step == 0) return corner(from);
    if (step == k_) return corner(to);
    if (from > to) {
      std::swap(from, to);
      step = k_ - step;
    }
    const auto key = std::make_tuple(from, to, step);
    auto found = edges_.find(key);
    if (found != edges_.end()) return found->second;
    const double s = double(step) / k_;
    const std::uint32_t v = push((1 - s) * corners_[from] + s * corners_[to]);
    edges_.emplace(key, v);
    return v;
  }

  std::uint32_t corner(std::uint32_t c) {
    auto found = cornerIds_.find(c);
    if (found != cornerIds_.end()) return found->second;
    const std::uint32_t v = push(corners_[c]);
    cornerIds_.emplace(c, v);
    return v;
  }

  std::uint32_t vertex(const TriangleIndices& t, std::uint32_t a, std::uint32_t b) {
    if (b == 0) return edgePoint(t[0], t[1], a);
    if (a == 0) return edgePoint(t[0], t[2], b);
    if (a + b == k_) return edgePoint(t[1], t[2], b);
    const DVec3 p = corners_[t[0]] + (double(a) / k_) * (corners_[t[1]] - corners_[t[0]]) +
                    (double(b) / k_) * (corners_[t[2]] - corners_[t[0]]);
    return push(p);
  }

  std::uint32_t push(const DVec3& p) {
    mesh_.vertices.push_back(p);
    return std::uint32_t(mesh_.vertices.size() - 1);
  }

  RadiosityMesh& mesh_;
  const std::vector<DVec3>& corners_;
  std::uint32_t k_;
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, std::uint32_t> edges_;
  std::map<std::uint32_t, std::uint32_t> cornerIds_;
};

Patch beginPatch(const RadiosityMesh& mesh, PatchSource source, std::uint32_t object, std::uint32_t triangle,
                 MaterialId material) {
  return {source, object, triangle, material, std::uint32_t(mesh.elements.size()), 0, 0.0};
}

void endPatch(RadiosityMesh& mesh, Patch p) {
  p.elementCount = std::uint32_t(mesh.elements.size()) - p.firstElement;
  for (std::uint32_t e = p.firstElement; e < p.firstElement + p.elementCount; ++e) p.area += mesh.elements[e].area;
  mesh.patches.push_back(p);
}

}  // namespace

std::vector<DVec3> RadiosityMesh::polygon(std::size_t element) const {
  const Element& e = elements[element];
  std::vector<DVec3> out;
  for (std::uint32_t k = 0; k < e.vertexCount; ++k) out.push_back(vertices[e.vertices[k]]);
  return out;
}

GridCounts quadGridCounts(const std::array<DVec3, 4>& c, const MeshingLimits& limits) {
  const double lu = std::max(glm::length(c[1] - c[0]), glm::length(c[2] - c[3]));
  const double lv = std::max(glm::length(c[3] - c[0]), glm::length(c[2] - c[1]));
  GridCounts g{countFor(lu, limits.maxElementEdge), countFor(lv, limits.maxElementEdge)};
  if (limits.maxElementArea > 0.0) {
    const double side = std::sqrt(limits.maxElementArea);
    g.nu = std::max(g.nu, countFor(lu, side));
    g.nv = std::max(g.nv, countFor(lv, side));
    // A planar bilinear map's Jacobian is linear in (u, v), so the largest
    // cell is a corner cell; split the longer cell side until it fits.
    while (largestCornerCell(c, g) > limits.maxElementArea * (1.0 + 1e-9)) {
      if (lu / g.nu >= lv / g.nv) ++g.nu;
      else ++g.nv;
    }
  }
  return g;
}

std::uint32_t triangleGridCount(const std::array<DVec3, 3>& c, const MeshingLimits& limits) {
  const double longest =
      std::max({glm::length(c[1] - c[0]), glm::length(c[2] - c[1]), glm::length(c[0] - c[2])});
  std::uint32_t k = countFor(longest, limits.maxElementEdge);
  if (limits.maxElementArea > 0.0) {
    const double area = 0.5 * glm::length(glm::cross(c[1] - c[0], c[2] - c[0]));
    k = std::max(k, std::uint32_t(std::ceil(std::sqrt(area / limits.maxElementArea) - 1e-9)));
  }
  return std::max(k, 1u);
}

void addPolygonPatch(RadiosityMesh& mesh, const std::vector<DVec3>& vertices, MaterialId material,
                     std::uint32_t object, const MeshingLimits& limits) {
  const std::uint32_t patchId = std::uint32_t(mesh.patches.size());
  Patch patch = beginPatch(mesh, PatchSource::Polygon, object, 0, material);
  if (vertices.size() == 4 && isConvexQuad(vertices)) {
    addQuadGrid(mesh, {vertices[0], vertices[1], vertices[2], vertices[3]}, patchId, material, limits);
  } else {
    std::vector<TriangleIndices> triangles;
    if (vertices.size() == 3) {
      triangles.push_back({0, 1, 2});
    } else {
      std::vector<Vec3> asFloat(vertices.begin(), vertices.end());
      triangles = triangulatePolygon(asFloat);
    }
    std::uint32_t k = 1;
    for (const TriangleIndices& t : triangles)
      k = std::max(k, triangleGridCount({vertices[t[0]], vertices[t[1]], vertices[t[2]]}, limits));
    TriangleGridBuilder grid(mesh, vertices, k);
    for (const TriangleIndices& t : triangles) grid.add(t, patchId, material);
  }
  endPatch(mesh, patch);
}

RadiosityMesh buildRadiosityMesh(const Scene& scene, const MeshingLimits& limits, Diagnostics& diagnostics,
                                 const WorkDone& solidsDone) {
  RadiosityMesh mesh;
  for (std::size_t p = 0; p < scene.polygons.size(); ++p) {
    const Polygon& polygon = scene.polygons[p];
    std::vector<DVec3> corners(polygon.vertices.begin(), polygon.vertices.end());
    addPolygonPatch(mesh, corners, polygon.material, std::uint32_t(p), limits);
  }
  for (std::size_t m = 0; m < scene.meshInstances.size(); ++m) {
    const MeshInstance& instance = scene.meshInstances[m];
    const TriangleMesh& source = scene.meshes[instance.mesh];
    std::vector<DVec3> corners;
    corners.reserve(source.positions.size());
    for (const Vec3& p : source.positions) corners.emplace_back(instance.worldFromObject.point(p));
    // One grid count for the whole mesh, so neighbouring triangles split their
    // shared edges alike and share those vertices.
    std::uint32_t k = 1;
    for (std::size_t t = 0; t < source.triangleCount(); ++t)
      k = std::max(k, triangleGridCount({corners[source.indices[3 * t]], corners[source.indices[3 * t + 1]],
                                         corners[source.indices[3 * t + 2]]},
                                        limits));
    TriangleGridBuilder grid(mesh, corners, k);
    for (std::size_t t = 0; t < source.triangleCount(); ++t) {
      const MaterialId material = source.faceMaterials.empty() ? instance.material : source.faceMaterials[t];
      Patch patch = beginPatch(mesh, PatchSource::MeshTriangle, std::uint32_t(m), std::uint32_t(t), material);
      grid.add({source.indices[3 * t], source.indices[3 * t + 1], source.indices[3 * t + 2]},
               std::uint32_t(mesh.patches.size()), material);
      endPatch(mesh, patch);
    }
  }
  addSolidPatches(mesh, scene, limits, diagnostics, solidsDone);
  return mesh;
}

}  // namespace penumbra
