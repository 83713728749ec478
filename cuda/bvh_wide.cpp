#include "cuda/bvh_wide.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "cuda/bvh_wide_traverse.h"
#include "engine/bounds.h"

namespace penumbra::cuda {

namespace {

using Box = Bounds3;

Vec3 position(const Float4& p) { return {p.x, p.y, p.z}; }

/// The binary tree again, with every box (the root's too) and each subtree's height.
struct TreeNode {
  Box box;
  int left = -1, right = -1;  // tree indices; a leaf has none
  int first = 0, count = 0;   // a leaf's triangles in GpuBvh::triangles
  int height = 0;             // binary levels below; 0 for a leaf
  std::size_t triangles = 0;  // in the whole subtree
  bool leaf() const { return left < 0; }
};

Box linkBox(const GpuBvhNode& n, int slot) {
  const Float4& xy = slot == 0 ? n.xy0 : n.xy1;
  Box b;
  b.lower = Vec3(xy.x, xy.z, slot == 0 ? n.z01.x : n.z01.z);
  b.upper = Vec3(xy.y, xy.w, slot == 0 ? n.z01.y : n.z01.w);
  return b;
}

/// Reads the binary layout back into a tree; a binary leaf of more than
/// kMaxWideLeafTriangles triangles becomes a subtree of halves.
Result<std::vector<TreeNode>> readBinaryTree(const GpuBvh& binary) {
  const std::size_t nodeCount = binary.nodes.size(), triangleCount = binary.triangles.size();
  if (nodeCount == 0 || triangleCount == 0) return Error{"buildGpuWideBvh: the binary BVH has no root or no triangle"};
  std::vector<TreeNode> tree(1);
  std::vector<std::pair<int, std::int32_t>> work;  // (tree index, binary node index)
  const GpuBvhNode& root = binary.nodes[0];
  const std::int32_t rootLinks[2] = {std::bit_cast<std::int32_t>(root.children.x),
                                     std::bit_cast<std::int32_t>(root.children.y)};
  if (rootLinks[0] < 0 && rootLinks[0] == rootLinks[1]) {
    // buildGpuBvh's tree of one leaf: both root children are that leaf; the wide root holds it once.
    tree[0].box = linkBox(root, 0);
    tree[0].first = ~rootLinks[0];
    tree[0].count = std::bit_cast<std::int32_t>(root.children.z);
  } else {
    tree[0].box = linkBox(root, 0);
    tree[0].box.extend(linkBox(root, 1));
    work.push_back({0, 0});
  }
  std::size_t visited = 0;
  while (!work.empty()) {
    const auto [index, binaryIndex] = work.back();
    work.pop_back();
    if (++visited > nodeCount) return Error{"buildGpuWideBvh: the binary BVH's links form a cycle"};
    const GpuBvhNode& n = binary.nodes[std::size_t(binaryIndex)];
    const std::int32_t links[2] = {std::bit_cast<std::int32_t>(n.children.x), std::bit_cast<std::int32_t>(n.children.y)};
    const std::int32_t counts[2] = {std::bit_cast<std::int32_t>(n.children.z), std::bit_cast<std::int32_t>(n.children.w)};
    for (int c = 0; c < 2; ++c) {
      TreeNode child;
      child.box = linkBox(n, c);
      if (links[c] >= 0) {
        if (std::size_t(links[c]) >= nodeCount) return Error{"buildGpuWideBvh: a node link is out of range"};
        work.push_back({int(tree.size()), links[c]});
      } else {
        child.first = ~links[c];
        child.count = counts[c];
      }
      (c == 0 ? tree[std::size_t(index)].left : tree[std::size_t(index)].right) = int(tree.size());
      tree.push_back(child);
    }
  }
  for (std::size_t i = 0; i < tree.size(); ++i) {
    if (!tree[i].leaf()) continue;
    const TreeNode leaf = tree[i];
    if (leaf.count < 1 || std::size_t(leaf.first) + std::size_t(leaf.count) > triangleCount)
      return Error{"buildGpuWideBvh: a leaf's triangle range is empty or out of range"};
    if (leaf.count <= kMaxWideLeafTriangles) continue;
    // Split in halves; the halves are appended, so this loop splits them again if needed.
    const int half = leaf.count / 2;
    for (int side = 0; side < 2; ++side) {
      TreeNode part;
      part.first = side == 0 ? leaf.first : leaf.first + half;
      part.count = side == 0 ? half : leaf.count - half;
      for (int t = part.first; t < part.first + part.count; ++t) {
        const GpuTriangle& tri = binary.triangles[std::size_t(t)];
        part.box.extend(position(tri.v0)), part.box.extend(position(tri.v1)), part.box.extend(position(tri.v2));
      }
      (side == 0 ? tree[i].left : tree[i].right) = int(tree.size());
      tree.push_back(part);
    }
  }
  // Children always come after their parent, so one backward sweep sets every height.
  for (std::size_t i = tree.size(); i-- > 0;) {
    TreeNode& n = tree[i];
    if (n.leaf()) {
      n.triangles = std::size_t(n.count);
    } else {
      n.height = 1 + std::max(tree[std::size_t(n.left)].height, tree[std::size_t(n.right)].height);
      n.triangles = tree[std::size_t(n.left)].triangles + tree[std::size_t(n.right)].triangles;
    }
  }
  return tree;
}

/// The smallest power-of-two scale (as its float exponent byte) whose 255
/// steps may cover `extent`; quantiseAxis steps it up if rounding says otherwise.
int firstExponentByte(double extent) {
  if (!(extent > 0.0)) return 1;  // a flat axis: every plane decodes to the origin (q = 0)
  int k = 0;
  const double m = std::frexp(extent / 255.0, &k);  // extent / 255 = m 2^k, m in [0.5, 1)
  const int e = m == 0.5 ? k - 1 : k;
  return std::clamp(e + 127, 1, 254);
}

/// Quantises one axis of the children's boxes; returns the exponent byte.
std::uint8_t quantiseAxis(GpuWideNode& node, int axis, const std::vector<Box>& boxes, float origin, float top) {
  for (int exponentByte = firstExponentByte(double(top) - double(origin));; ++exponentByte) {
    const float scale = detail::wideScale(std::uint32_t(exponentByte));
    const double step = double(scale);
    bool covered = true;
    for (std::size_t s = 0; s < boxes.size() && covered; ++s) {
      const float lo = boxes[s].lower[axis], hi = boxes[s].upper[axis];
      // A first guess in double, then outward until the decoded plane, as the traversal computes it, holds.
      double q = std::floor((double(lo) - double(origin)) / step);
      std::uint32_t qlo = std::uint32_t(std::clamp(q, 0.0, 255.0));
      while (qlo > 0 && detail::decodeWidePlane(origin, scale, qlo) > lo) --qlo;
      q = std::ceil((double(hi) - double(origin)) / step);
      std::uint32_t qhi = std::uint32_t(std::clamp(q, 0.0, 255.0));
      while (qhi < 255 && detail::decodeWidePlane(origin, scale, qhi) < hi) ++qhi;
      // decode(0) is the origin, the union's lower corner, so only the upper plane can fail.
      covered = detail::decodeWidePlane(origin, scale, qhi) >= hi;
      node.planes[2 * axis][s] = std::uint8_t(qlo);
      node.planes[2 * axis + 1][s] = std::uint8_t(qhi);
    }
    // At 2^127 the top step overflows to +inf, which covers any finite plane.
    if (covered || exponentByte == 254) return std::uint8_t(exponentByte);
  }
}

void quantise(GpuWideNode& node, const std::vector<Box>& boxes) {
  Box all;
  for (const Box& b : boxes) all.extend(b);
  for (int axis = 0; axis < 3; ++axis) {
    node.origin[axis] = all.lower[axis];
    node.exponent[axis] = quantiseAxis(node, axis, boxes, all.lower[axis], all.upper[axis]);
  }
}

struct CollapseItem {
  std::uint32_t wideIndex;
  int treeIndex;
  int budget;   // stack entries this node and its descendants may still push on any path
  int pushed;   // entries its ancestors pushed (for the stats, independent of the budget rule)
  int depth;
};

}  // namespace

Result<GpuWideBvh> buildGpuWideBvh(const GpuBvh& binary, const WideBvhOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Result<std::vector<TreeNode>> read = readBinaryTree(binary);
  if (!read.ok()) return read.error();
  const std::vector<TreeNode>& tree = read.value();
  const std::size_t mergeUpTo = std::size_t(std::clamp(options.mergeLeavesUpTo, 0, kMaxWideLeafTriangles));
  // A wide leaf: a binary leaf, or (merging) a whole subtree of few triangles.
  auto wideLeaf = [&](int c) { return tree[std::size_t(c)].leaf() || tree[std::size_t(c)].triangles <= mergeUpTo; };
  if (tree[0].height > kWideStackSize - 1)
    return Error{"buildGpuWideBvh: the binary BVH is " + std::to_string(tree[0].height) +
                 " levels deep; the wide traversal's stack bounds it at " + std::to_string(kWideStackSize - 1)};

  GpuWideBvh wide;
  wide.triangles.reserve(binary.triangles.size());
  wide.nodes.push_back(GpuWideNode{});
  std::vector<CollapseItem> work{{0, 0, kWideStackSize - 1, 0, 0}};
  std::vector<int> children, leafStack;
  std::vector<Box> boxes;
  while (!work.empty()) {
    const CollapseItem item = work.back();
    work.pop_back();
    const TreeNode& root = tree[std::size_t(item.treeIndex)];
    children.clear();
    if (wideLeaf(item.treeIndex)) {
      children.push_back(item.treeIndex);  // the wide root of a one-leaf tree
    } else {
      children = {root.left, root.right};
    }
    auto height = [&](int c) { return tree[std::size_t(c)].height; };
    // Greedy collapse: open the inner child of largest area, as long as the
    // node's pushes (children - 1) plus the deepest binary path below any
    // child stay within the budget. Since a subtree of height h needs at
    // most h pushes even as binary nodes, the budget never runs out below.
    while (children.size() < std::size_t(kWideArity)) {
      int best = -1;
      double bestArea = -1.0;
      for (std::size_t i = 0; i < children.size(); ++i) {
        const TreeNode& c = tree[std::size_t(children[i])];
        if (wideLeaf(children[i])) continue;
        int deepest = std::max(height(c.left), height(c.right));
        for (std::size_t j = 0; j < children.size(); ++j)
          if (j != i) deepest = std::max(deepest, height(children[j]));
        const int pushesAfter = int(children.size());  // (children + 1) - 1
        if (pushesAfter + deepest > item.budget) continue;
        if (c.box.surfaceAreaInDouble() > bestArea) bestArea = c.box.surfaceAreaInDouble(), best = int(i);
      }
      if (best < 0) break;
      const TreeNode& opened = tree[std::size_t(children[std::size_t(best)])];
      children[std::size_t(best)] = opened.left;
      children.insert(children.begin() + best + 1, opened.right);
    }

    GpuWideNode node{};
    const std::size_t childBase = wide.nodes.size();
    node.childBase = std::uint32_t(childBase);
    node.triangleBase = std::uint32_t(wide.triangles.size());
    std::fill(std::begin(node.meta), std::end(node.meta), kWideEmptySlot);
    boxes.clear();
    const int pushes = int(children.size()) - 1;
    std::size_t inner = 0;
    for (std::size_t s = 0; s < children.size(); ++s) {
      const TreeNode& c = tree[std::size_t(children[s])];
      boxes.push_back(c.box);
      if (wideLeaf(children[s])) {
        node.meta[s] = std::uint8_t(wide.triangles.size() - node.triangleBase);
        // The binary leaves of the subtree (one, unless merging), left to right.
        leafStack.assign(1, children[s]);
        while (!leafStack.empty()) {
          const TreeNode& l = tree[std::size_t(leafStack.back())];
          leafStack.pop_back();
          if (!l.leaf()) {
            leafStack.push_back(l.right), leafStack.push_back(l.left);
            continue;
          }
          for (int t = l.first; t < l.first + l.count; ++t) {
            GpuTriangle tri = binary.triangles[std::size_t(t)];
            tri.v1.w = std::bit_cast<float>(0u);
            wide.triangles.push_back(tri);
          }
        }
        wide.triangles.back().v1.w = std::bit_cast<float>(1u);
        ++wide.stats.leaves;
      } else {
        node.meta[s] = std::uint8_t(inner);
        node.innerMask = std::uint8_t(node.innerMask | (1u << s));
        ++inner;
      }
    }
    wide.stats.worstCaseStack = std::max(wide.stats.worstCaseStack, 1 + item.pushed + pushes);
    quantise(node, boxes);
    wide.nodes[item.wideIndex] = node;
    wide.nodes.resize(childBase + inner);
    wide.stats.innerChildren += inner;
    wide.stats.maxDepth = std::max(wide.stats.maxDepth, item.depth);
    // Children in reverse, so that the first is collapsed next (depth-first node order).
    for (std::size_t s = children.size(); s-- > 0;) {
      if (wideLeaf(children[s])) continue;
      const std::uint32_t index = std::uint32_t(childBase + node.meta[s]);
      work.push_back({index, children[s], item.budget - pushes, item.pushed + pushes, item.depth + 1});
    }
  }
  // The traversal's sentinel and leaf links (~first triangle) must not collide with node indices.
  if (wide.nodes.size() >= std::size_t(0x76543210) || wide.triangles.size() > std::size_t(std::numeric_limits<std::int32_t>::max()))
    return Error{"buildGpuWideBvh: too many nodes or triangles for 31-bit links"};

  wide.stats.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  wide.stats.nodes = wide.nodes.size();
  wide.stats.triangles = binary.stats.triangles;
  return wide;
}

}  // namespace penumbra::cuda
