#pragma once
// The tree hierarchical radiosity refines over (radiosity/hierarchical.h):
// clusters of patches at the top, a bounding-volume hierarchy built top-down
// by median split of the roots' centroids along the box's longest axis, and
// under each root element (an element of the mesher's mesh, a whole polygon
// or mesh triangle when the mesher has no limits) a quadtree split on demand:
// a quad into four by its edge midpoints and centre, a triangle into four by
// its edge midpoints, as adaptive.h splits. Midpoints are shared by edge
// within a patch, so the leaves meet vertex to vertex where they are split
// alike, and a hanging vertex lies exactly on its coarse neighbour's edge:
// the display snaps it (snapHangingVertices), with no 2:1 rule needed.
//
// Nodes live in one vector and are named by index: root element e is node e.
#include <array>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "engine/math.h"
#include "radiosity/mesher.h"
#include "radiosity/system.h"

namespace penumbra {

inline constexpr std::uint32_t kNoNode = 0xffffffffu;

struct HierarchyNode {
  DVec3 centroid{0.0};
  DVec3 normal{0.0};    // elements: unit front normal; clusters: unused
  DVec3 lo{0.0}, hi{0.0};  // bounding box
  double area = 0.0;    // elements: the polygon's; clusters: the sum of their members'
  double radius = 0.0;  // of the bounding sphere about the centroid
  /// Clusters only: sum over member elements of A_k max(0, +-n_k[axis]), the
  /// projected area the cluster shows along +x, -x, +y, -y, +z, -z.
  std::array<double, 6> axisArea{};
  /// Clusters only: sum of A_k n_k (the vector area) and the upper triangle
  /// of sum A_k n_k n_k^T (xx, yy, zz, xy, xz, yz), for projectedArea.
  DVec3 vectorArea{0.0};
  std::array<double, 6> normalMoment{};
  DVec3 reflectance{0.0};  // elements: the material's; clusters: the largest of their members'
  DVec3 emission{0.0};     // elements only
  std::array<std::uint32_t, 4> vertices{};  // elements: into Hierarchy::vertices
  std::uint32_t vertexCount = 0;            // 3 or 4; 0 for clusters
  std::uint32_t parent = kNoNode;
  std::array<std::uint32_t, 4> children{kNoNode, kNoNode, kNoNode, kNoNode};  // clusters 2, split elements 4
  std::uint32_t childCount = 0;
  std::uint32_t patch = 0;       // elements: the mesh patch
  std::uint32_t rootElement = 0; // elements: the mesher element it descends from
  MaterialId material = 0;
  std::uint8_t depth = 0;        // elements: quadtree levels below the root element

  bool cluster() const { return vertexCount == 0; }
  bool leaf() const { return childCount == 0; }
  /// The mesh element this (element) node is, its vertices indexing Hierarchy::vertices.
  Element asElement() const {
    Element e;
    e.vertices = vertices;
    e.vertexCount = vertexCount;
    e.patch = patch;
    e.material = material;
    e.area = area;
    e.centroid = centroid;
    e.normal = normal;
    return e;
  }
};

/// How small refinement may make an element: it is split only while larger
/// than one of the limits (area or longest edge; 0 is no limit), and never
/// more than maxDepth levels below its root element.
struct ElementFloor {
  double area = 0.0;
  double edge = 0.0;
  int maxDepth = 6;  // at most 255 (the depth is a byte)
};

class Hierarchy {
 public:
  /// Roots: every element of `mesh`, with rho and E from `system` (same ids).
  Hierarchy(const RadiosityMesh& mesh, const RadiositySystem& system, ElementFloor floor);

  std::uint32_t root() const { return root_; }
  const HierarchyNode& operator[](std::uint32_t i) const { return nodes_[i]; }
  std::size_t size() const { return nodes_.size(); }
  std::span<const HierarchyNode> nodes() const { return nodes_; }
  std::span<const DVec3> vertices() const { return vertices_; }

  /// Whether `i` has or can be given children.
  bool splittable(std::uint32_t i) const;
  /// Gives element `i` its four children if it has none (not thread-safe).
  void split(std::uint32_t i);

  /// The element's corners, counter-clockwise from its front.
  std::vector<DVec3> polygon(std::uint32_t element) const;
  /// A point of node `i` for (u, v, w) in [0, 1)^3: uniform over an element;
  /// in a cluster, a member chosen with probability by area, then uniform on it.
  DVec3 samplePoint(std::uint32_t i, double u, double v, double w, DVec3& normal) const;
  /// Projected area along unit direction d (towards the viewer): A max(0,
  /// n.d) for an element; for a cluster an upper bound on sum A_k max(0,
  /// n_k.d), the least of two: sum_axis |d_a| axisArea (exact for members
  /// facing along the axes), and (S + V.d) / 2 with V the vector area and
  /// S = sqrt(A d^T M d) >= sum A_k |n_k.d| (Cauchy-Schwarz; exact for a
  /// flat cluster, 15 % over A/4 for normals spread evenly, as on a sphere,
  /// where the per-axis bound is up to 73 % over it).
  double projectedArea(std::uint32_t i, const DVec3& d) const;

  /// The leaves in patch order (each root element's leaves in quadtree order)
  /// as a mesh: the unknowns the rest of the pipeline sees. leafNode[e] is
  /// the node of element e. The mesh's midpoints let the display snap hanging vertices.
  RadiosityMesh leafMesh(const RadiosityMesh& roots, std::vector<std::uint32_t>& leafNode) const;
  std::size_t bytes() const;

 private:
  std::uint32_t buildClusters(std::vector<std::uint32_t>& items, std::size_t begin, std::size_t end,
                              std::uint32_t parent);
  std::uint32_t midpoint(std::uint32_t a, std::uint32_t b);
  std::uint32_t addVertex(const DVec3& p);
  void setElementGeometry(HierarchyNode& n) const;
  void collectLeaves(std::uint32_t i, std::vector<std::uint32_t>& out) const;

  std::vector<HierarchyNode> nodes_;
  std::vector<DVec3> vertices_;
  std::vector<EdgeMidpoint> midpoints_;
  std::unordered_map<std::uint64_t, std::uint32_t> midpointOf_;  // edge (vertex ids, smaller first) -> its midpoint
  std::uint32_t root_ = kNoNode;
  std::size_t rootElements_ = 0;
  ElementFloor floor_;
};

}  // namespace penumbra
