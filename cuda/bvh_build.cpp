#include "cuda/bvh_build.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <limits>

#include "engine/bounds.h"
#include "engine/polygon_triangulate.h"

namespace penumbra::cuda {

namespace {

using Box = Bounds3;

struct PrimRef {
  Box box;
  Vec3 centroid;
  std::uint32_t triangle;
};

/// The binary tree before flattening; leaves own refs[first, first + count).
struct BuildNode {
  Box box;
  int left = -1, right = -1;
  int first = 0, count = 0;
  bool leaf() const { return left < 0; }
};

float asFloat(std::int32_t i) { return std::bit_cast<float>(i); }

/// The bin of a centroid coordinate, in double: (c - lo) and bins / extent
/// overflow or underflow in float at the ends of its range (coordinates near
/// 3e38, extents near 1e-38), and a NaN index would leave the bin array.
int binOf(float c, double lo, double scale, int bins) {
  const double x = (double(c) - lo) * scale;
  return x >= 1.0 ? int(std::min(x, double(bins - 1))) : 0;  // NaN: bin 0
}

class Builder {
 public:
  Builder(std::vector<PrimRef>& refs, const BvhBuildOptions& options) : refs_(refs), options_(options) {}

  std::vector<BuildNode> run() {
    Box all;
    for (const PrimRef& r : refs_) all.extend(r.box);
    nodes_.push_back({all, -1, -1, 0, int(refs_.size())});
    // Explicit work list: the depth of a degenerate input would overflow a recursion.
    std::vector<std::pair<int, int>> work{{0, 0}};
    while (!work.empty()) {
      const auto [index, depth] = work.back();
      work.pop_back();
      maxDepth_ = std::max(maxDepth_, depth);
      int mid = 0;
      // The depth cap bounds the kernels' traversal stack; only pathological inputs reach it.
      if (depth >= kMaxBvhDepth || !split(index, mid)) continue;
      const BuildNode parent = nodes_[std::size_t(index)];
      const int left = int(nodes_.size());
      nodes_.push_back(makeNode(parent.first, mid - parent.first));
      nodes_.push_back(makeNode(mid, parent.first + parent.count - mid));
      nodes_[std::size_t(index)].left = left;
      nodes_[std::size_t(index)].right = left + 1;
      work.push_back({left + 1, depth + 1});
      work.push_back({left, depth + 1});
    }
    return std::move(nodes_);
  }

  int maxDepth() const { return maxDepth_; }

 private:
  BuildNode makeNode(int first, int count) const {
    BuildNode n;
    for (int i = first; i < first + count; ++i) n.box.extend(refs_[std::size_t(i)].box);
    n.first = first;
    n.count = count;
    return n;
  }

  /// Chooses the SAH split of node `index`; false when a leaf is cheaper (or
  /// the node is small and no split helps). On true, refs are partitioned at `mid`.
  bool split(int index, int& mid) {
    const BuildNode& node = nodes_[std::size_t(index)];
    const int first = node.first, count = node.count;
    if (count <= 1) return false;
    Box centroids;
    for (int i = first; i < first + count; ++i) centroids.extend(refs_[std::size_t(i)].centroid);

    const int bins = std::max(2, options_.bins);
    double bestCost = std::numeric_limits<double>::infinity();
    int bestAxis = -1, bestBin = 0;
    std::vector<Box> binBox(static_cast<std::size_t>(bins));
    std::vector<int> binCount(static_cast<std::size_t>(bins));
    std::vector<double> rightArea(static_cast<std::size_t>(bins));
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = centroids.lower[axis], extent = double(centroids.upper[axis]) - lo;
      if (!(extent > 0.0)) continue;
      const double scale = double(bins) / extent;
      std::fill(binBox.begin(), binBox.end(), Box{});
      std::fill(binCount.begin(), binCount.end(), 0);
      for (int i = first; i < first + count; ++i) {
        const PrimRef& r = refs_[std::size_t(i)];
        const int b = binOf(r.centroid[axis], lo, scale, bins);
        binBox[std::size_t(b)].extend(r.box);
        ++binCount[std::size_t(b)];
      }
      Box sweep;
      for (int b = bins - 1; b > 0; --b) {
        sweep.extend(binBox[std::size_t(b)]);
        rightArea[std::size_t(b)] = sweep.surfaceAreaInDouble();
      }
      Box leftBox;
      int leftCount = 0;
      for (int b = 1; b < bins; ++b) {  // split between bin b - 1 and bin b
        leftBox.extend(binBox[std::size_t(b - 1)]);
        leftCount += binCount[std::size_t(b - 1)];
        const double cost = leftBox.surfaceAreaInDouble() * leftCount + rightArea[std::size_t(b)] * (count - leftCount);
        if (leftCount > 0 && leftCount < count && cost < bestCost) {
          bestCost = cost;
          bestAxis = axis;
          bestBin = b;
        }
      }
    }

    const double nodeArea = node.box.surfaceAreaInDouble();
    const double leafCost = count;
    const double splitCost = options_.traversalCost + (nodeArea > 0.0 ? bestCost / nodeArea : 0.0);
    if (bestAxis < 0) {
      // All centroids coincide: no plane separates them; split the list in half if it is too long.
      if (count <= options_.maxLeafTriangles) return false;
      mid = first + count / 2;
      return true;
    }
    if (count <= options_.maxLeafTriangles && leafCost <= splitCost) return false;

    const double lo = centroids.lower[bestAxis];
    const double scale = double(bins) / (double(centroids.upper[bestAxis]) - lo);
    auto begin = refs_.begin() + first;
    auto it = std::partition(begin, begin + count,
                             [&](const PrimRef& r) { return binOf(r.centroid[bestAxis], lo, scale, bins) < bestBin; });
    mid = int(it - refs_.begin());
    return true;
  }

  std::vector<PrimRef>& refs_;
  const BvhBuildOptions& options_;
  std::vector<BuildNode> nodes_;
  int maxDepth_ = 0;
};

void setChild(GpuBvhNode& out, int slot, const BuildNode& child, std::int32_t link) {
  Float4& xy = slot == 0 ? out.xy0 : out.xy1;
  xy = {child.box.lower.x, child.box.upper.x, child.box.lower.y, child.box.upper.y};
  if (slot == 0) {
    out.z01.x = child.box.lower.z;
    out.z01.y = child.box.upper.z;
    out.children.x = asFloat(link);
    out.children.z = asFloat(child.leaf() ? child.count : 0);
  } else {
    out.z01.z = child.box.lower.z;
    out.z01.w = child.box.upper.z;
    out.children.y = asFloat(link);
    out.children.w = asFloat(child.leaf() ? child.count : 0);
  }
}

}  // namespace

std::uint32_t TriangleSoup::fromEmbree(std::uint32_t geomId, std::uint32_t primId, std::uint32_t instId) const {
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  const std::uint32_t top = instId != kNone ? instId : geomId;
  if (top == kNone || top >= firstTriangleOfGeometry.size()) return kNone;
  return firstTriangleOfGeometry[top] + primId;
}

TriangleSoup flattenScene(const Scene& scene) {
  TriangleSoup soup;
  for (std::size_t i = 0; i < scene.meshInstances.size(); ++i) {
    const MeshInstance& instance = scene.meshInstances[i];
    const TriangleMesh& mesh = scene.meshes[instance.mesh];
    if (mesh.triangleCount() == 0) continue;
    soup.firstTriangleOfGeometry.push_back(std::uint32_t(soup.size()));
    const bool identity = instance.worldFromObject.isIdentity();
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = mesh.positions[mesh.indices[3 * t + std::size_t(k)]];
        soup.vertices.push_back(identity ? p : instance.worldFromObject.point(p));
      }
      soup.sources.push_back({TriangleOrigin::MeshInstance, std::uint32_t(i), std::uint32_t(t)});
    }
  }
  // EmbreeScene puts every polygon into one geometry and skips those without a usable normal.
  const std::uint32_t polygonStart = std::uint32_t(soup.size());
  bool anyPolygonTriangle = false;
  for (std::size_t k = 0; k < scene.polygons.size(); ++k) {
    const Polygon& polygon = scene.polygons[k];
    if (polygon.vertices.size() < 3 || !isFinite(polygon.normal())) continue;
    std::uint32_t primitive = 0;
    for (const TriangleIndices& tri : triangulatePolygon(polygon.vertices)) {
      for (std::uint32_t v : tri) soup.vertices.push_back(polygon.vertices[v]);
      soup.sources.push_back({TriangleOrigin::Polygon, std::uint32_t(k), primitive++});
      anyPolygonTriangle = true;
    }
  }
  if (anyPolygonTriangle) soup.firstTriangleOfGeometry.push_back(polygonStart);
  return soup;
}

Result<GpuBvh> buildGpuBvh(const std::vector<Vec3>& vertices, const BvhBuildOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t triangleCount = vertices.size() / 3;
  if (triangleCount > std::size_t(std::numeric_limits<std::int32_t>::max()))
    return Error{"buildGpuBvh: at most 2^31 - 1 triangles"};

  std::vector<PrimRef> refs(triangleCount);
  for (std::size_t t = 0; t < triangleCount; ++t) {
    PrimRef& r = refs[t];
    for (int k = 0; k < 3; ++k) r.box.extend(vertices[3 * t + std::size_t(k)]);
    r.centroid = 0.5f * r.box.lower + 0.5f * r.box.upper;  // lo + hi overflows near 3e38
    r.triangle = std::uint32_t(t);
  }

  GpuBvh bvh;
  Builder builder(refs, options);
  std::vector<BuildNode> tree = triangleCount ? builder.run() : std::vector<BuildNode>{BuildNode{}};

  // Inner build nodes become GPU nodes in depth-first order (the left child
  // right after its parent, which keeps the near path in one cache region).
  std::vector<std::int32_t> gpuIndex(tree.size(), -1);
  std::vector<int> order;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const BuildNode& n = tree[std::size_t(i)];
    if (n.leaf()) continue;
    gpuIndex[std::size_t(i)] = std::int32_t(order.size());
    order.push_back(i);
    stack.push_back(n.right);
    stack.push_back(n.left);
  }

  // Triangles are stored in ref order, which the partitioning left grouped by leaf.
  bvh.triangles.resize(triangleCount);
  for (std::size_t i = 0; i < triangleCount; ++i) {
    const std::uint32_t t = refs[i].triangle;
    const Vec3& a = vertices[3 * t];
    const Vec3& b = vertices[3 * t + 1];
    const Vec3& c = vertices[3 * t + 2];
    bvh.triangles[i] = {{a.x, a.y, a.z, std::bit_cast<float>(t)}, {b.x, b.y, b.z, 0.0f}, {c.x, c.y, c.z, 0.0f}};
  }
  if (triangleCount == 0) {
    // No triangles: one degenerate triangle at the origin (det = 0, never hit)
    // keeps the root's leaf non-empty, so that the leaf loop needs no count.
    bvh.triangles.push_back({{0.0f, 0.0f, 0.0f, std::bit_cast<float>(0u)}, {0.0f, 0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f, 0.0f}});
    tree[0].count = 1;
    tree[0].box.extend(Vec3(0.0f));
  }
  for (const BuildNode& n : tree)
    if (n.leaf() && n.count > 0) bvh.triangles[std::size_t(n.first + n.count - 1)].v1.w = std::bit_cast<float>(1u);

  const double rootArea = tree[0].box.surfaceAreaInDouble();
  double sah = 0.0;
  std::size_t leaves = 0;
  auto link = [&](int child) -> std::int32_t {
    const BuildNode& c = tree[std::size_t(child)];
    if (c.leaf()) {
      ++leaves;
      if (rootArea > 0.0) sah += c.box.surfaceAreaInDouble() / rootArea * c.count;
      return ~std::int32_t(c.first);
    }
    return gpuIndex[std::size_t(child)];
  };

  if (tree[0].leaf()) {
    // A tree that is one leaf: both children of the root are that leaf (an
    // inverted "empty" box would pass the min/max slab test). Testing its
    // triangles twice is harmless: the second hit is never closer.
    GpuBvhNode root{};
    setChild(root, 0, tree[0], link(0));
    setChild(root, 1, tree[0], ~std::int32_t(tree[0].first));
    bvh.nodes.push_back(root);
  } else {
    bvh.nodes.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const BuildNode& n = tree[std::size_t(order[k])];
      if (rootArea > 0.0) sah += options.traversalCost * n.box.surfaceAreaInDouble() / rootArea;
      setChild(bvh.nodes[k], 0, tree[std::size_t(n.left)], link(n.left));
      setChild(bvh.nodes[k], 1, tree[std::size_t(n.right)], link(n.right));
    }
  }

  bvh.stats.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  bvh.stats.nodes = bvh.nodes.size();
  bvh.stats.leaves = leaves;
  bvh.stats.triangles = triangleCount;
  bvh.stats.maxDepth = builder.maxDepth();
  bvh.stats.sahCost = sah;
  return bvh;
}

}  // namespace penumbra::cuda
