#include "csg/csg_mesh.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "csg/tessellate.h"
#include "engine/shape_intersect.h"

namespace penumbra {

namespace {

/// The distance below which BSP classification calls a point on a plane,
/// relative to the tree's size: far above double rounding, far below a facet.
constexpr double kRelativePlaneEpsilon = 1e-7;

class PolygonBuilder {
 public:
  PolygonBuilder(const CsgTree& tree, double tolerance)
      : tree_(tree), tolerance_(tolerance), materials_(csgLeafMaterials(tree)), extent_(csgFiniteLeafBounds(tree)) {
    epsilon_ = kRelativePlaneEpsilon * (extent_.empty() ? 1.0 : std::max(1e-30, double(glm::length(extent_.diagonal()))));
  }

  std::vector<BspPolygon> build(std::uint32_t index) const {
    const CsgNode& n = tree_.node(index);
    if (n.isLeaf()) {
      const MaterialId material = materials_[index].value_or(0);
      std::vector<BspPolygon> polygons;
      if (n.kind == CsgNodeKind::Torus) {
        polygons = tessellate(n.torus, tolerance_ / scaleOf(n.worldFromNode), material);
      } else if (n.kind == CsgNodeKind::Mesh) {
        polygons = tessellate(tree_.meshes[n.mesh], material);
      } else {
        // The half-space's square must cross the tree where the tree is, so its extent is in the shape's space.
        const Bounds3 local = extent_.empty() ? extent_ : n.worldFromNode.inverse().bounds(extent_);
        polygons = tessellate(n.shape, tolerance_ / scaleOf(n.worldFromNode), material, local);
      }
      transformPolygons(polygons, n.worldFromNode);
      return polygons;
    }
    std::vector<BspPolygon> result = build(tree_.child(n, 0));
    for (std::uint32_t i = 1; i < n.childCount; ++i) {
      std::vector<BspPolygon> operand = build(tree_.child(n, i));
      switch (n.op) {
        case CsgOp::Union: result = bspUnion(std::move(result), std::move(operand), epsilon_); break;
        case CsgOp::Intersection: result = bspIntersection(std::move(result), std::move(operand), epsilon_); break;
        case CsgOp::Difference: result = bspDifference(std::move(result), std::move(operand), epsilon_); break;
      }
    }
    return result;
  }

 private:
  /// The largest stretch of the transform, so that the object-space tolerance keeps the world one.
  static double scaleOf(const Transform& t) {
    const Mat3 m(t.m);
    return std::max({double(glm::length(m[0])), double(glm::length(m[1])), double(glm::length(m[2])), 1e-30});
  }

  const CsgTree& tree_;
  double tolerance_;
  std::vector<std::optional<MaterialId>> materials_;
  Bounds3 extent_;
  double epsilon_;
};

/// Integer cell coordinates packed into one key for hashing.
struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    return std::size_t(k.x * 73856093LL) ^ std::size_t(k.y * 19349663LL) ^ std::size_t(k.z * 83492791LL);
  }
};

class Grid {
 public:
  explicit Grid(double cell) : cell_(cell) {}
  CellKey key(const DVec3& p) const {
    return {std::int64_t(std::floor(p.x / cell_)), std::int64_t(std::floor(p.y / cell_)),
            std::int64_t(std::floor(p.z / cell_))};
  }
  void insert(const DVec3& p, std::uint32_t id) { cells_[key(p)].push_back(id); }
  /// Every id in the cells that the box [lo, hi] overlaps.
  template <class Visit>
  void visit(const DVec3& lo, const DVec3& hi, Visit f) const {
    const CellKey a = key(lo), b = key(hi);
    for (std::int64_t x = a.x; x <= b.x; ++x)
      for (std::int64_t y = a.y; y <= b.y; ++y)
        for (std::int64_t z = a.z; z <= b.z; ++z) {
          const auto it = cells_.find({x, y, z});
          if (it != cells_.end())
            for (std::uint32_t id : it->second) f(id);
        }
  }

 private:
  double cell_;
  std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> cells_;
};

/// A face no wider than the weld distance anywhere: its area below weldDistance times its perimeter.
bool isSliver(const std::vector<std::uint32_t>& face, const std::vector<DVec3>& vertices, double weldDistance) {
  if (face.size() < 3) return true;
  DVec3 twiceArea(0.0);
  double perimeter = 0.0;
  for (std::size_t i = 0; i < face.size(); ++i) {
    const DVec3& a = vertices[face[i]];
    const DVec3& b = vertices[face[(i + 1) % face.size()]];
    twiceArea += glm::cross(a - vertices[face[0]], b - vertices[face[0]]);
    perimeter += glm::length(b - a);
  }
  return 0.5 * glm::length(twiceArea) <= weldDistance * perimeter;
}

}  // namespace

Result<std::vector<BspPolygon>> csgPolygons(const CsgTree& tree, double tolerance) {
  const std::string problem = csgTreeProblem(tree);
  if (!problem.empty()) return Error{problem};
  if (!(tolerance > 0.0)) return Error{tree.name + ": the tessellation tolerance must be positive"};
  return PolygonBuilder(tree, tolerance).build(tree.root);
}

TriangleMesh weldPolygons(const std::vector<BspPolygon>& polygons, double weldDistance) {
  // 1. Weld: one vertex per position, within weldDistance.
  std::vector<DVec3> vertices;
  Grid weldGrid(std::max(weldDistance, 1e-300));
  std::vector<std::vector<std::uint32_t>> faces;
  for (const BspPolygon& p : polygons) {
    std::vector<std::uint32_t> face;
    for (const DVec3& v : p.vertices) {
      std::uint32_t found = std::uint32_t(-1);
      weldGrid.visit(v - DVec3(weldDistance), v + DVec3(weldDistance), [&](std::uint32_t id) {
        if (found == std::uint32_t(-1) && glm::length(vertices[id] - v) <= weldDistance) found = id;
      });
      if (found == std::uint32_t(-1)) {
        found = std::uint32_t(vertices.size());
        vertices.push_back(v);
        weldGrid.insert(v, found);
      }
      if (face.empty() || face.back() != found) face.push_back(found);
    }
    while (face.size() > 1 && face.front() == face.back()) face.pop_back();
    // Slivers the booleans cut between nearly coincident planes collapse to
    // no width once welded; their neighbours' T-junction vertices close the gap.
    if (isSliver(face, vertices, weldDistance)) face.clear();
    faces.push_back(std::move(face));
  }

  // 2. T-junctions: vertices lying inside another face's edge join that edge.
  Bounds3 box;
  for (const DVec3& v : vertices) box.extend(Vec3(v));
  const double cell = std::max(double(maxComponent(box.diagonal())) / 64.0, weldDistance * 4.0);
  Grid edgeGrid(std::max(cell, 1e-300));
  for (std::uint32_t i = 0; i < vertices.size(); ++i) edgeGrid.insert(vertices[i], i);
  const double onEdge = 4.0 * weldDistance;
  for (std::vector<std::uint32_t>& face : faces) {
    std::vector<std::uint32_t> refined;
    for (std::size_t e = 0; e < face.size(); ++e) {
      const std::uint32_t ia = face[e], ib = face[(e + 1) % face.size()];
      const DVec3 a = vertices[ia], ab = vertices[ib] - a;
      const double length2 = glm::dot(ab, ab);
      std::vector<std::pair<double, std::uint32_t>> inserted;
      edgeGrid.visit(glm::min(a, vertices[ib]) - DVec3(onEdge), glm::max(a, vertices[ib]) + DVec3(onEdge),
                     [&](std::uint32_t id) {
                       if (id == ia || id == ib || length2 == 0.0) return;
                       const double t = glm::dot(vertices[id] - a, ab) / length2;
                       if (t <= 0.0 || t >= 1.0) return;
                       if (glm::length(a + t * ab - vertices[id]) < onEdge) inserted.push_back({t, id});
                     });
      std::sort(inserted.begin(), inserted.end());
      refined.push_back(ia);
      for (const auto& [t, id] : inserted) refined.push_back(id);
    }
    face = std::move(refined);
  }

  // 3. Triangles: faces are convex, so a fan around their centroid has no
  // degenerate triangles even where T-junction vertices lie on an edge.
  TriangleMesh mesh;
  mesh.name = "csg";
  mesh.smoothShading = false;
  for (const DVec3& v : vertices) mesh.positions.push_back(Vec3(v));
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::vector<std::uint32_t>& face = faces[f];
    if (face.size() < 3) continue;
    const MaterialId material = polygons[f].material;
    if (face.size() == 3) {
      mesh.indices.insert(mesh.indices.end(), face.begin(), face.end());
      mesh.faceMaterials.push_back(material);
      continue;
    }
    DVec3 centroid(0.0);
    for (std::uint32_t i : face) centroid += vertices[i];
    const std::uint32_t centre = std::uint32_t(mesh.positions.size());
    mesh.positions.push_back(Vec3(centroid / double(face.size())));
    for (std::size_t i = 0; i < face.size(); ++i) {
      mesh.indices.insert(mesh.indices.end(), {centre, face[i], face[(i + 1) % face.size()]});
      mesh.faceMaterials.push_back(material);
    }
  }
  mesh.padForEmbree();
  return mesh;
}

Result<TriangleMesh> csgMesh(const CsgTree& tree, double tolerance) {
  Result<std::vector<BspPolygon>> polygons = csgPolygons(tree, tolerance);
  if (!polygons) return polygons.error();
  const Bounds3 extent = csgFiniteLeafBounds(tree);
  const double size = extent.empty() ? 1.0 : double(glm::length(extent.diagonal()));
  // BSP split points lie on both polygons of an edge to within double rounding,
  // so welding needs no more than a few ulps of the scene's size.
  TriangleMesh mesh = weldPolygons(polygons.value(), 1e-9 * size);
  mesh.name = tree.name;
  return mesh;
}

}  // namespace penumbra
