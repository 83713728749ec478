#include "csg/mesh_leaf.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace penumbra {

namespace {

constexpr int kLeafTriangles = 4;
constexpr int kStackDepth = 64;
/// Crossings one line may make with one mesh leaf; a line through more
/// (a mesh with well over a hundred layers along it) keeps the first found.
constexpr int kMaxCrossings = 256;
constexpr double kPiD = 3.14159265358979323846;

struct BuildTriangle {
  Bounds3 box;
  Vec3 centroid;
  std::uint32_t index;
};

class BvhBuilder {
 public:
  BvhBuilder(std::vector<BuildTriangle>& triangles, float pad) : triangles_(triangles), pad_(pad) {}

  std::vector<CsgMeshNode> nodes;

  void build(std::uint32_t begin, std::uint32_t end) {
    const std::uint32_t self = std::uint32_t(nodes.size());
    nodes.push_back({});
    Bounds3 box, centroids;
    for (std::uint32_t i = begin; i < end; ++i) {
      box.extend(triangles_[i].box);
      centroids.extend(triangles_[i].centroid);
    }
    nodes[self].box = Bounds3(box.lower - Vec3(pad_), box.upper + Vec3(pad_));
    const Vec3 spread = centroids.diagonal();
    const int axis = spread.x >= spread.y && spread.x >= spread.z ? 0 : spread.y >= spread.z ? 1 : 2;
    if (end - begin <= kLeafTriangles || !(spread[axis] > 0.0f)) {
      nodes[self].offset = begin;
      nodes[self].count = end - begin;
      return;
    }
    const std::uint32_t middle = begin + (end - begin) / 2;
    std::nth_element(triangles_.begin() + begin, triangles_.begin() + middle, triangles_.begin() + end,
                     [axis](const BuildTriangle& a, const BuildTriangle& b) { return a.centroid[axis] < b.centroid[axis]; });
    build(begin, middle);
    nodes[self].offset = std::uint32_t(nodes.size());
    nodes[self].count = 0;
    build(middle, end);
  }

 private:
  std::vector<BuildTriangle>& triangles_;
  float pad_;
};

/// Woop, Benthin and Wald's watertight ray-triangle test, in double, on the
/// whole line. False when the line misses the triangle or lies in its plane.
bool crossTriangle(const DVec3& origin, const DVec3& direction, const DVec3& p0, const DVec3& p1, const DVec3& p2,
                   double& t, DVec3& barycentric) {
  const DVec3 ad = glm::abs(direction);
  int kz = ad.x >= ad.y && ad.x >= ad.z ? 0 : ad.y >= ad.z ? 1 : 2;
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (direction[kz] < 0.0) std::swap(kx, ky);  // keeps the winding's sign
  const double sx = -direction[kx] / direction[kz], sy = -direction[ky] / direction[kz], sz = 1.0 / direction[kz];
  const DVec3 a = p0 - origin, b = p1 - origin, c = p2 - origin;
  const double ax = a[kx] + sx * a[kz], ay = a[ky] + sy * a[kz];
  const double bx = b[kx] + sx * b[kz], by = b[ky] + sy * b[kz];
  const double cx = c[kx] + sx * c[kz], cy = c[ky] + sy * c[kz];
  const double u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
  if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
  const double det = u + v + w;
  if (det == 0.0) return false;
  t = (u * sz * a[kz] + v * sz * b[kz] + w * sz * c[kz]) / det;
  barycentric = DVec3(u, v, w) / det;
  return std::isfinite(t);
}

template <class Visit>
void forEachCrossing(const CsgMeshLeaf& mesh, const Ray& ray, Visit visit) {
  if (mesh.nodes.empty()) return;
  Ray line = ray;
  line.tMin = -kInfinity;
  line.tMax = kInfinity;
  const DVec3 origin(ray.origin), direction(ray.direction);
  std::uint32_t stack[kStackDepth];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const CsgMeshNode& node = mesh.nodes[stack[--top]];
    if (slabs(node.box, line).empty()) continue;
    if (node.count == 0) {
      const std::uint32_t self = std::uint32_t(&node - mesh.nodes.data());
      // The BVH is balanced (median splits), so 64 levels hold any mesh that fits in memory.
      if (top + 2 > kStackDepth) continue;
      stack[top++] = node.offset;
      stack[top++] = self + 1;
      continue;
    }
    for (std::uint32_t tri = node.offset; tri < node.offset + node.count; ++tri) {
      const DVec3 p0(mesh.positions[mesh.indices[3 * tri]]), p1(mesh.positions[mesh.indices[3 * tri + 1]]),
          p2(mesh.positions[mesh.indices[3 * tri + 2]]);
      double t;
      DVec3 barycentric;
      if (!crossTriangle(origin, direction, p0, p1, p2, t, barycentric)) continue;
      const bool entering = glm::dot(glm::cross(p1 - p0, p2 - p0), direction) < 0.0;
      visit(tri, t, entering, barycentric);
    }
  }
}

}  // namespace

std::size_t CsgMeshLeaf::bytes() const {
  return positions.capacity() * sizeof(Vec3) + indices.capacity() * sizeof(std::uint32_t) +
         nodes.capacity() * sizeof(CsgMeshNode);
}

CsgMeshLeaf buildCsgMeshLeaf(const TriangleMesh& mesh, int maxSpans) {
  CsgMeshLeaf leaf;
  leaf.positions = mesh.positions;
  leaf.maxSpans = std::clamp(maxSpans, 1, kCsgMaxSpans);
  std::vector<BuildTriangle> triangles;
  triangles.reserve(mesh.triangleCount());
  for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
    Bounds3 box;
    for (int k = 0; k < 3; ++k) box.extend(mesh.positions[mesh.indices[3 * t + k]]);
    triangles.push_back({box, box.center(), t});
  }
  const Bounds3 all = mesh.bounds();
  // Far above float rounding of the coordinates, far below any triangle worth modelling.
  const float size = all.empty() ? 1.0f
                                 : std::max(maxComponent(all.diagonal()),
                                            std::max(maxComponent(glm::abs(all.lower)), maxComponent(glm::abs(all.upper))));
  BvhBuilder builder(triangles, 1e-5f * size);
  if (!triangles.empty()) builder.build(0, std::uint32_t(triangles.size()));
  leaf.nodes = std::move(builder.nodes);
  leaf.indices.reserve(mesh.indices.size());
  for (const BuildTriangle& t : triangles)
    for (int k = 0; k < 3; ++k) leaf.indices.push_back(mesh.indices[3 * t.index + k]);
  return leaf;
}

int csgMeshCrossings(const CsgMeshLeaf& mesh, const Ray& ray, CsgMeshCrossing* out, int capacity) {
  int count = 0;
  forEachCrossing(mesh, ray, [&](std::uint32_t tri, double t, bool entering, const DVec3&) {
    if (count < capacity) out[count] = {float(t), tri, entering};
    ++count;
  });
  return count;
}

void csgMeshSpans(const CsgMeshLeaf& mesh, const Ray& ray, float eps, std::uint16_t leafId, CsgSpanList& out) {
  out.count = 0;
  CsgMeshCrossing crossings[kMaxCrossings];
  const int n = std::min(csgMeshCrossings(mesh, ray, crossings, kMaxCrossings), kMaxCrossings);
  std::sort(crossings, crossings + n, [](const CsgMeshCrossing& a, const CsgMeshCrossing& b) { return a.t < b.t; });
  int depth = 0;
  float start = 0.0f;
  for (int i = 0; i < n;) {
    // One group: crossings each within eps of the previous one.
    int j = i + 1;
    bool enters = crossings[i].entering, exits = !crossings[i].entering;
    while (j < n && crossings[j].t - crossings[j - 1].t <= eps) {
      enters |= crossings[j].entering;
      exits |= !crossings[j].entering;
      ++j;
    }
    const float t = crossings[i].t;
    i = j;
    if (enters == exits) continue;  // touches the surface and stays on its side
    if (enters) {
      if (depth++ == 0) start = t;
      continue;
    }
    if (depth == 0 || --depth > 0) continue;  // an exit before any entry: a crossing lost to rounding
    const CsgSpan span{{start, leafId, 0, 0}, {t, leafId, 0, 0}};
    if (out.count < mesh.maxSpans) out.push(span);
    else out.spans[out.count - 1].exit = span.exit;
  }
}

SurfacePoint csgMeshSurface(const CsgMeshLeaf& mesh, const Ray& ray, float t) {
  double best = kInfinity;
  std::uint32_t triangle = 0;
  DVec3 weights(1.0 / 3.0);
  forEachCrossing(mesh, ray, [&](std::uint32_t tri, double at, bool, const DVec3& barycentric) {
    if (std::fabs(at - double(t)) < best) {
      best = std::fabs(at - double(t));
      triangle = tri;
      weights = barycentric;
    }
  });
  SurfacePoint sp{};
  if (mesh.indices.empty()) return sp;
  const Vec3& p0 = mesh.positions[mesh.indices[3 * triangle]];
  const Vec3& p1 = mesh.positions[mesh.indices[3 * triangle + 1]];
  const Vec3& p2 = mesh.positions[mesh.indices[3 * triangle + 2]];
  const Vec3 b(weights);
  sp.p = b.x * p0 + b.y * p1 + b.z * p2;
  // pbrt-v4's bound for a point from barycentrics.
  sp.pError = gammaBound(7) * (glm::abs(b.x * p0) + glm::abs(b.y * p1) + glm::abs(b.z * p2));
  const Vec3 n = glm::cross(p1 - p0, p2 - p0);
  sp.normal = glm::length(n) > 0.0f ? glm::normalize(n) : Vec3(0.0f, 1.0f, 0.0f);
  sp.uv = Vec2(b.y, b.z);
  return sp;
}

double csgMeshWindingNumber(const CsgMeshLeaf& mesh, const Vec3& point) {
  const DVec3 p(point);
  double total = 0.0;
  for (std::size_t tri = 0; tri < mesh.triangleCount(); ++tri) {
    const DVec3 a = DVec3(mesh.positions[mesh.indices[3 * tri]]) - p;
    const DVec3 b = DVec3(mesh.positions[mesh.indices[3 * tri + 1]]) - p;
    const DVec3 c = DVec3(mesh.positions[mesh.indices[3 * tri + 2]]) - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    // Van Oosterom and Strackee's formula for the solid angle of a triangle.
    const double numerator = glm::dot(a, glm::cross(b, c));
    const double denominator = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * kPiD);
}

}  // namespace penumbra
