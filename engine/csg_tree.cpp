#include "engine/csg_tree.h"

#include <algorithm>

#include <fmt/format.h>

#include "engine/shape_intersect.h"

namespace penumbra {

namespace {

std::uint32_t addLeafNode(CsgTree& tree, CsgNode node) {
  tree.nodes.push_back(std::move(node));
  return std::uint32_t(tree.nodes.size() - 1);
}

/// Children before parents, so each node's capacity is computed once.
void computeCapacities(const CsgTree& tree, std::uint32_t index, std::vector<CsgCapacity>& out) {
  const CsgNode& n = tree.node(index);
  if (n.kind == CsgNodeKind::Shape) {
    out[index] = {1, 1, 1};
    return;
  }
  if (n.kind == CsgNodeKind::Torus) {
    out[index] = {2, 1, 1};
    return;
  }
  if (n.kind == CsgNodeKind::Mesh) {
    const std::size_t triangles = n.mesh < tree.meshes.size() ? tree.meshes[n.mesh].triangleCount() : 0;
    out[index] = {int(std::clamp<std::size_t>(triangles / 2, 1, kCsgMeshLeafSpans)), 1, 1};
    return;
  }
  for (std::uint32_t i = 0; i < n.childCount; ++i) computeCapacities(tree, tree.child(n, i), out);
  CsgCapacity total;
  const std::vector<std::uint32_t> order = csgOperandOrder(tree, index, out);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const CsgCapacity& c = out[order[i]];
    // Every child after the first is evaluated while the accumulator waits.
    total.pendingLists = std::max(total.pendingLists, c.pendingLists + (i > 0 ? 1 : 0));
    total.depth = std::max(total.depth, c.depth + 1);
    if (i == 0) total.spans = c.spans;
    else if (n.op == CsgOp::Intersection) total.spans = std::max(1, total.spans + c.spans - 1);
    else total.spans += c.spans;
  }
  out[index] = total;
}

/// Depth-first over the tree without recursion limits mattering in practice:
/// trees deep enough to exhaust the call stack are refused by depth first.
std::string problemAt(const CsgTree& tree, std::uint32_t index, std::uint32_t depth,
                      std::optional<MaterialId> inherited) {
  const CsgNode& n = tree.node(index);
  const std::string& label = n.name.empty() ? tree.name : n.name;
  if (depth > 1000) return fmt::format("{}: the CSG tree is nested more than 1000 levels deep", label);
  if (Transform::isDegenerate(n.worldFromNode.m))
    return fmt::format("{}: the transform, composed with its parents', is degenerate (singular or nearly so)",
                       label);
  const std::optional<MaterialId> material = n.material ? n.material : inherited;
  if (n.isLeaf()) {
    if (n.kind == CsgNodeKind::Mesh && n.mesh >= tree.meshes.size())
      return fmt::format("{}: this CSG mesh leaf names mesh {} of the tree's {}", label, n.mesh, tree.meshes.size());
    if (!material) return fmt::format("{}: this CSG leaf has no material; name one on it or on a node above it", label);
    return {};
  }
  if (n.childCount == 0)
    return fmt::format("{}: this CSG {} has no children; give it at least {}", label,
                       n.op == CsgOp::Union ? "union" : n.op == CsgOp::Intersection ? "intersection" : "difference",
                       n.op == CsgOp::Difference ? "two" : "one");
  if (n.op == CsgOp::Difference && n.childCount < 2)
    return fmt::format("{}: a CSG difference needs at least two children (the first minus the rest), got one; "
                       "use the child directly or add the solids to subtract",
                       label);
  for (std::uint32_t i = 0; i < n.childCount; ++i) {
    std::string p = problemAt(tree, tree.child(n, i), depth + 1, material);
    if (!p.empty()) return p;
  }
  return {};
}

void resolveMaterials(const CsgTree& tree, std::uint32_t index, std::optional<MaterialId> inherited,
                      std::vector<std::optional<MaterialId>>& out) {
  const CsgNode& n = tree.node(index);
  const std::optional<MaterialId> material = n.material ? n.material : inherited;
  out[index] = material;
  for (std::uint32_t i = 0; i < n.childCount; ++i) resolveMaterials(tree, tree.child(n, i), material, out);
}

}  // namespace

std::uint32_t CsgTree::addShape(const Shape& shape, const Transform& worldFromNode,
                                std::optional<MaterialId> material) {
  CsgNode n;
  n.kind = CsgNodeKind::Shape;
  n.shape = shape;
  n.worldFromNode = worldFromNode;
  n.material = material;
  return addLeafNode(*this, std::move(n));
}

std::uint32_t CsgTree::addTorus(const Torus& t, const Transform& worldFromNode, std::optional<MaterialId> material) {
  CsgNode n;
  n.kind = CsgNodeKind::Torus;
  n.torus = t;
  n.worldFromNode = worldFromNode;
  n.material = material;
  return addLeafNode(*this, std::move(n));
}

std::uint32_t CsgTree::addMesh(TriangleMesh mesh, const Transform& worldFromNode, std::optional<MaterialId> material) {
  CsgNode n;
  n.kind = CsgNodeKind::Mesh;
  n.mesh = std::uint32_t(meshes.size());
  n.worldFromNode = worldFromNode;
  n.material = material;
  meshes.push_back(std::move(mesh));
  return addLeafNode(*this, std::move(n));
}

std::uint32_t CsgTree::addOperation(CsgOp op, std::initializer_list<std::uint32_t> operands,
                                    std::optional<MaterialId> material) {
  return addOperation(op, std::vector<std::uint32_t>(operands), material);
}

std::uint32_t CsgTree::addOperation(CsgOp op, const std::vector<std::uint32_t>& operands,
                                    std::optional<MaterialId> material) {
  CsgNode n;
  n.kind = CsgNodeKind::Operation;
  n.op = op;
  n.firstChild = std::uint32_t(children.size());
  n.childCount = std::uint32_t(operands.size());
  n.material = material;
  children.insert(children.end(), operands.begin(), operands.end());
  nodes.push_back(std::move(n));
  root = std::uint32_t(nodes.size() - 1);
  return root;
}

void CsgTree::transformSubtree(std::uint32_t index, const Transform& t) {
  CsgNode& n = nodes[index];
  n.worldFromNode = t * n.worldFromNode;
  for (std::uint32_t i = 0; i < n.childCount; ++i) transformSubtree(children[n.firstChild + i], t);
}

std::size_t CsgTree::leafCount() const {
  return std::size_t(std::count_if(nodes.begin(), nodes.end(), [](const CsgNode& n) { return n.isLeaf(); }));
}

std::vector<std::uint32_t> csgOperandOrder(const CsgTree& tree, std::uint32_t operation,
                                           const std::vector<CsgCapacity>& capacities) {
  const CsgNode& n = tree.node(operation);
  std::vector<std::uint32_t> order(tree.children.begin() + n.firstChild,
                                   tree.children.begin() + n.firstChild + n.childCount);
  if (order.size() < 2 || n.op == CsgOp::Difference) return order;
  // The operand that needs the most pending lists goes first, where it costs
  // no extra one (Sethi-Ullman); a difference's first operand is fixed.
  const auto heaviest = std::max_element(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return capacities[a].pendingLists < capacities[b].pendingLists;
  });
  std::iter_swap(order.begin(), heaviest);
  return order;
}

std::vector<CsgCapacity> csgNodeCapacities(const CsgTree& tree) {
  std::vector<CsgCapacity> out(tree.nodes.size());
  if (tree.root < tree.nodes.size()) computeCapacities(tree, tree.root, out);
  return out;
}

CsgCapacity csgCapacityNeeded(const CsgTree& tree) {
  if (tree.nodes.empty() || tree.root >= tree.nodes.size()) return {};
  return csgNodeCapacities(tree)[tree.root];
}

std::string csgTreeProblem(const CsgTree& tree) {
  if (tree.nodes.empty() || tree.root >= tree.nodes.size())
    return fmt::format("{}: the CSG tree is empty; give it an \"op\" and \"children\"", tree.name);
  std::string problem = problemAt(tree, tree.root, 0, std::nullopt);
  if (!problem.empty()) return problem;
  if (tree.leafCount() > kCsgMaxLeaves)
    return fmt::format("{}: the CSG tree has {} leaves, more than the {} one tree may hold; split it", tree.name,
                       tree.leafCount(), kCsgMaxLeaves);
  const CsgCapacity need = csgCapacityNeeded(tree);
  if (need.spans > kCsgMaxSpans)
    return fmt::format("{}: a ray may cross this CSG tree in up to {} separate spans, more than the {} the tracer "
                       "holds per ray; split its largest union into several CSG objects",
                       tree.name, need.spans, kCsgMaxSpans);
  if (need.pendingLists > kCsgMaxPendingLists)
    return fmt::format("{}: the CSG tree nests too deeply to the right: evaluating it holds {} span lists at once, "
                       "more than the {} the tracer has; put the deepest child of each operation first",
                       tree.name, need.pendingLists, kCsgMaxPendingLists);
  return {};
}

Bounds3 csgLeafLocalBounds(const CsgTree& tree, const CsgNode& leaf) {
  switch (leaf.kind) {
    case CsgNodeKind::Torus: return shapeBounds(leaf.torus);
    case CsgNodeKind::Mesh: return leaf.mesh < tree.meshes.size() ? tree.meshes[leaf.mesh].bounds() : Bounds3();
    case CsgNodeKind::Shape: return shapeBounds(leaf.shape);
    case CsgNodeKind::Operation: break;
  }
  return {};
}

namespace {

bool isBounded(const Bounds3& b) { return isFinite(b.lower) && isFinite(b.upper); }

Bounds3 everywhere() {
  Bounds3 b;
  b.lower = Vec3(-kInfinity);
  b.upper = Vec3(kInfinity);
  return b;
}

}  // namespace

Bounds3 csgNodeBounds(const CsgTree& tree, std::uint32_t index) {
  const CsgNode& n = tree.node(index);
  if (n.isLeaf()) {
    const Bounds3 local = csgLeafLocalBounds(tree, n);
    return isBounded(local) ? n.worldFromNode.bounds(local) : everywhere();
  }
  if (n.childCount == 0) return {};
  Bounds3 bounds = csgNodeBounds(tree, tree.child(n, 0));
  if (n.op == CsgOp::Difference) return bounds;  // what is subtracted only ever shrinks it
  for (std::uint32_t i = 1; i < n.childCount; ++i) {
    const Bounds3 operand = csgNodeBounds(tree, tree.child(n, i));
    if (n.op == CsgOp::Union) bounds.extend(operand);
    else bounds = bounds.intersect(operand);
  }
  return bounds;
}

Bounds3 csgFiniteLeafBounds(const CsgTree& tree) {
  Bounds3 extent;
  for (const CsgNode& n : tree.nodes) {
    if (!n.isLeaf()) continue;
    const Bounds3 local = csgLeafLocalBounds(tree, n);
    if (isBounded(local)) extent.extend(n.worldFromNode.bounds(local));
  }
  return extent;
}

std::vector<std::optional<MaterialId>> csgLeafMaterials(const CsgTree& tree) {
  std::vector<std::optional<MaterialId>> out(tree.nodes.size());
  if (!tree.nodes.empty()) resolveMaterials(tree, tree.root, std::nullopt, out);
  return out;
}

}  // namespace penumbra
