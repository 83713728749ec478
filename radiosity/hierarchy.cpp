#include "radiosity/hierarchy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "radiosity/element_geometry.h"

namespace penumbra {
namespace {

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

}  // namespace

Hierarchy::Hierarchy(const RadiosityMesh& mesh, const RadiositySystem& system, ElementFloor floor)
    : vertices_(mesh.vertices), midpoints_(mesh.midpoints), floor_(floor) {
  rootElements_ = mesh.size();
  nodes_.reserve(2 * mesh.size());
  for (std::size_t e = 0; e < mesh.size(); ++e) {
    const Element& el = mesh.elements[e];
    HierarchyNode n;
    n.vertices = el.vertices;
    n.vertexCount = el.vertexCount;
    n.normal = el.normal;
    n.patch = el.patch;
    n.rootElement = std::uint32_t(e);
    n.material = el.material;
    n.reflectance = system.reflectance[e];
    n.emission = system.emission[e];
    setElementGeometry(n);
    nodes_.push_back(n);
  }
  for (const EdgeMidpoint& m : mesh.midpoints) midpointOf_.emplace(edgeKey(m.a, m.b), m.midpoint);
  if (mesh.size() == 0) return;
  std::vector<std::uint32_t> items(mesh.size());
  for (std::uint32_t i = 0; i < items.size(); ++i) items[i] = i;
  root_ = buildClusters(items, 0, items.size(), kNoNode);
}

void Hierarchy::setElementGeometry(HierarchyNode& n) const {
  const DVec3& p0 = vertices_[n.vertices[0]];
  DVec3 weighted(0.0);
  n.area = 0.0;
  n.lo = n.hi = p0;
  for (std::uint32_t k = 1; k < n.vertexCount; ++k) {
    n.lo = glm::min(n.lo, vertices_[n.vertices[k]]);
    n.hi = glm::max(n.hi, vertices_[n.vertices[k]]);
  }
  for (std::uint32_t k = 1; k + 1 < n.vertexCount; ++k) {
    const DVec3& p1 = vertices_[n.vertices[k]];
    const DVec3& p2 = vertices_[n.vertices[k + 1]];
    const double a = 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
    n.area += a;
    weighted += a * (p0 + p1 + p2) / 3.0;
  }
  n.centroid = n.area > 0.0 ? weighted / n.area : p0;
  n.radius = 0.0;
  for (std::uint32_t k = 0; k < n.vertexCount; ++k)
    n.radius = std::max(n.radius, glm::length(vertices_[n.vertices[k]] - n.centroid));
}

std::uint32_t Hierarchy::buildClusters(std::vector<std::uint32_t>& items, std::size_t begin, std::size_t end,
                                       std::uint32_t parent) {
  if (end - begin == 1) {
    nodes_[items[begin]].parent = parent;
    return items[begin];
  }
  DVec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (std::size_t k = begin; k < end; ++k) {
    lo = glm::min(lo, nodes_[items[k]].centroid);
    hi = glm::max(hi, nodes_[items[k]].centroid);
  }
  const DVec3 extent = hi - lo;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  const std::size_t mid = begin + (end - begin) / 2;
  std::nth_element(items.begin() + std::ptrdiff_t(begin), items.begin() + std::ptrdiff_t(mid),
                   items.begin() + std::ptrdiff_t(end),
                   [&](std::uint32_t a, std::uint32_t b) { return nodes_[a].centroid[axis] < nodes_[b].centroid[axis]; });
  const std::uint32_t self = std::uint32_t(nodes_.size());
  nodes_.emplace_back();
  nodes_[self].parent = parent;
  const std::uint32_t left = buildClusters(items, begin, mid, self);
  const std::uint32_t right = buildClusters(items, mid, end, self);
  HierarchyNode& c = nodes_[self];
  c.children[0] = left;
  c.children[1] = right;
  c.childCount = 2;
  c.lo = glm::min(nodes_[left].lo, nodes_[right].lo);
  c.hi = glm::max(nodes_[left].hi, nodes_[right].hi);
  c.area = nodes_[left].area + nodes_[right].area;
  c.centroid = c.area > 0.0 ? (nodes_[left].area * nodes_[left].centroid + nodes_[right].area * nodes_[right].centroid) / c.area
                            : 0.5 * (c.lo + c.hi);
  c.radius = 0.0;
  for (int k = 0; k < 8; ++k) {
    const DVec3 corner((k & 1) ? c.hi.x : c.lo.x, (k & 2) ? c.hi.y : c.lo.y, (k & 4) ? c.hi.z : c.lo.z);
    c.radius = std::max(c.radius, glm::length(corner - c.centroid));
  }
  for (const std::uint32_t child : {left, right}) {
    const HierarchyNode& n = nodes_[child];
    c.reflectance = glm::max(c.reflectance, n.reflectance);
    if (n.cluster()) {
      for (int a = 0; a < 6; ++a) c.axisArea[std::size_t(a)] += n.axisArea[std::size_t(a)];
      c.vectorArea += n.vectorArea;
      for (int a = 0; a < 6; ++a) c.normalMoment[std::size_t(a)] += n.normalMoment[std::size_t(a)];
    } else {
      const DVec3& m = n.normal;
      c.vectorArea += n.area * m;
      const std::array<double, 6> moment{m.x * m.x, m.y * m.y, m.z * m.z, m.x * m.y, m.x * m.z, m.y * m.z};
      for (int a = 0; a < 6; ++a) c.normalMoment[std::size_t(a)] += n.area * moment[std::size_t(a)];
      for (int a = 0; a < 3; ++a) {
        c.axisArea[std::size_t(2 * a)] += n.area * std::max(0.0, n.normal[a]);
        c.axisArea[std::size_t(2 * a + 1)] += n.area * std::max(0.0, -n.normal[a]);
      }
    }
  }
  return self;
}

bool Hierarchy::splittable(std::uint32_t i) const {
  const HierarchyNode& n = nodes_[i];
  if (!n.leaf() || n.cluster()) return true;
  if (n.depth >= floor_.maxDepth) return false;
  if (floor_.area > 0.0 && n.area > floor_.area) return true;
  if (floor_.edge > 0.0)
    for (std::uint32_t k = 0; k < n.vertexCount; ++k)
      if (glm::length(vertices_[n.vertices[k]] - vertices_[n.vertices[(k + 1) % n.vertexCount]]) > floor_.edge)
        return true;
  // With no limit at all, maxDepth alone bounds the quadtree.
  return floor_.area <= 0.0 && floor_.edge <= 0.0;
}

std::uint32_t Hierarchy::addVertex(const DVec3& p) {
  vertices_.push_back(p);
  return std::uint32_t(vertices_.size() - 1);
}

std::uint32_t Hierarchy::midpoint(std::uint32_t a, std::uint32_t b) {
  const auto [it, inserted] = midpointOf_.emplace(edgeKey(a, b), 0u);
  if (inserted) {
    it->second = addVertex(0.5 * (vertices_[a] + vertices_[b]));
    midpoints_.push_back({std::min(a, b), std::max(a, b), it->second});
  }
  return it->second;
}

void Hierarchy::split(std::uint32_t i) {
  if (!nodes_[i].leaf() || nodes_[i].cluster()) return;
  const HierarchyNode parent = nodes_[i];
  const auto& v = parent.vertices;
  std::vector<std::array<std::uint32_t, 4>> corners;
  if (parent.vertexCount == 4) {
    const std::uint32_t m01 = midpoint(v[0], v[1]), m12 = midpoint(v[1], v[2]), m23 = midpoint(v[2], v[3]),
                        m30 = midpoint(v[3], v[0]);
    const std::uint32_t c = addVertex(0.25 * (vertices_[v[0]] + vertices_[v[1]] + vertices_[v[2]] + vertices_[v[3]]));
    corners = {{v[0], m01, c, m30}, {m01, v[1], m12, c}, {c, m12, v[2], m23}, {m30, c, m23, v[3]}};
  } else {
    const std::uint32_t m01 = midpoint(v[0], v[1]), m12 = midpoint(v[1], v[2]), m20 = midpoint(v[2], v[0]);
    corners = {{v[0], m01, m20, 0}, {m01, v[1], m12, 0}, {m20, m12, v[2], 0}, {m01, m12, m20, 0}};
  }
  for (std::size_t k = 0; k < 4; ++k) {
    HierarchyNode child = parent;
    child.vertices = corners[k];
    child.parent = i;
    child.children = {kNoNode, kNoNode, kNoNode, kNoNode};
    child.childCount = 0;
    child.depth = std::uint8_t(parent.depth + 1);
    setElementGeometry(child);
    nodes_[i].children[k] = std::uint32_t(nodes_.size());
    nodes_.push_back(child);
  }
  nodes_[i].childCount = 4;
}

std::vector<DVec3> Hierarchy::polygon(std::uint32_t element) const {
  const HierarchyNode& n = nodes_[element];
  std::vector<DVec3> out(n.vertexCount);
  for (std::uint32_t k = 0; k < n.vertexCount; ++k) out[k] = vertices_[n.vertices[k]];
  return out;
}

DVec3 Hierarchy::samplePoint(std::uint32_t i, double u, double v, double w, DVec3& normal) const {
  // w picks the member: rescaled at each level so that it stays uniform in [0, 1).
  while (nodes_[i].cluster()) {
    const HierarchyNode& c = nodes_[i];
    const double left = c.area > 0.0 ? nodes_[c.children[0]].area / c.area : 0.5;
    if (w < left) {
      w = left > 0.0 ? w / left : 0.0;
      i = c.children[0];
    } else {
      w = left < 1.0 ? (w - left) / (1.0 - left) : 0.0;
      i = c.children[1];
    }
    w = std::min(w, 0.999999999);
  }
  normal = nodes_[i].normal;
  const HierarchyNode& n = nodes_[i];
  std::array<DVec3, 4> p;
  for (std::uint32_t k = 0; k < n.vertexCount; ++k) p[k] = vertices_[n.vertices[k]];
  return samplePolygon(std::span<const DVec3>(p.data(), n.vertexCount), u, v);
}

double Hierarchy::projectedArea(std::uint32_t i, const DVec3& d) const {
  const HierarchyNode& n = nodes_[i];
  if (!n.cluster()) return n.area * std::max(0.0, glm::dot(n.normal, d));
  double sum = 0.0;
  for (int a = 0; a < 3; ++a) sum += std::abs(d[a]) * n.axisArea[std::size_t(d[a] >= 0.0 ? 2 * a : 2 * a + 1)];
  const std::array<double, 6>& m = n.normalMoment;
  const double dMd = m[0] * d.x * d.x + m[1] * d.y * d.y + m[2] * d.z * d.z +
                     2.0 * (m[3] * d.x * d.y + m[4] * d.x * d.z + m[5] * d.y * d.z);
  const double twoSided = std::sqrt(std::max(0.0, n.area * dMd));
  const double moment = 0.5 * (twoSided + glm::dot(n.vectorArea, d));
  return std::clamp(moment, 0.0, sum);
}

void Hierarchy::collectLeaves(std::uint32_t i, std::vector<std::uint32_t>& out) const {
  const HierarchyNode& n = nodes_[i];
  if (n.leaf()) {
    out.push_back(i);
    return;
  }
  for (std::uint32_t k = 0; k < n.childCount; ++k) collectLeaves(n.children[k], out);
}

RadiosityMesh Hierarchy::leafMesh(const RadiosityMesh& roots, std::vector<std::uint32_t>& leafNode) const {
  RadiosityMesh mesh;
  mesh.vertices = vertices_;
  mesh.midpoints = midpoints_;
  mesh.patches = roots.patches;
  leafNode.clear();
  for (Patch& patch : mesh.patches) {
    const std::uint32_t first = std::uint32_t(leafNode.size());
    for (std::uint32_t e = patch.firstElement; e < patch.firstElement + patch.elementCount; ++e)
      collectLeaves(e, leafNode);
    patch.firstElement = first;
    patch.elementCount = std::uint32_t(leafNode.size()) - first;
  }
  mesh.elements.reserve(leafNode.size());
  for (const std::uint32_t i : leafNode) {
    const HierarchyNode& n = nodes_[i];
    mesh.elements.push_back(n.asElement());
  }
  return mesh;
}

std::size_t Hierarchy::bytes() const {
  return nodes_.capacity() * sizeof(HierarchyNode) + vertices_.capacity() * sizeof(DVec3) +
         midpoints_.capacity() * sizeof(EdgeMidpoint) + midpointOf_.size() * 32;
}

}  // namespace penumbra
