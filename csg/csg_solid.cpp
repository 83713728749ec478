#include "csg/csg_solid.h"

#include <algorithm>

#include "engine/shape_intersect.h"

namespace penumbra {

namespace {

bool isBounded(const Bounds3& b) { return isFinite(b.lower) && isFinite(b.upper); }

Bounds3 unbounded() {
  Bounds3 b;
  b.lower = Vec3(-kInfinity);
  b.upper = Vec3(kInfinity);
  return b;
}

class Compiler {
 public:
  Compiler(const CsgTree& tree, CsgSolid& solid)
      : tree_(tree), solid_(solid), materials_(csgLeafMaterials(tree)), capacities_(csgNodeCapacities(tree)) {}

  /// Emits the node's program and returns its bounds.
  Bounds3 emit(std::uint32_t index) {
    const CsgNode& n = tree_.node(index);
    if (n.isLeaf()) return emitLeaf(index);
    const std::vector<std::uint32_t> order = csgOperandOrder(tree_, index, capacities_);
    const CsgStep step = n.op == CsgOp::Union          ? CsgStep::Union
                         : n.op == CsgOp::Intersection ? CsgStep::Intersection
                                                       : CsgStep::Difference;
    Bounds3 bounds = emit(order[0]);
    for (std::size_t i = 1; i < order.size(); ++i) {
      const Bounds3 operand = emit(order[i]);
      solid_.program.push_back({step, 0});
      if (n.op == CsgOp::Union) bounds.extend(operand);
      else if (n.op == CsgOp::Intersection) bounds = bounds.intersect(operand);
    }
    return bounds;
  }

 private:
  Bounds3 emitLeaf(std::uint32_t index) {
    const CsgNode& n = tree_.node(index);
    CsgLeaf leaf;
    leaf.worldFromLeaf = n.worldFromNode;
    leaf.leafFromWorld = n.worldFromNode.inverse();
    leaf.shape = n.shape;
    leaf.torus = n.torus;
    leaf.kind = n.kind;
    leaf.identity = n.worldFromNode.isIdentity();
    leaf.material = materials_[index].value_or(0);
    leaf.node = index;
    const Bounds3 local = n.kind == CsgNodeKind::Torus ? shapeBounds(n.torus) : shapeBounds(n.shape);
    leaf.bounded = isBounded(local);
    leaf.worldBounds = leaf.bounded ? n.worldFromNode.bounds(local) : unbounded();
    solid_.program.push_back({CsgStep::PushLeaf, std::uint16_t(solid_.leaves.size())});
    solid_.leaves.push_back(leaf);
    if (!leaf.bounded) return unbounded();
    finite_.extend(leaf.worldBounds);
    return leaf.worldBounds;
  }

  const CsgTree& tree_;
  CsgSolid& solid_;
  std::vector<std::optional<MaterialId>> materials_;
  std::vector<CsgCapacity> capacities_;

 public:
  Bounds3 finite_;  // all bounded leaves together: the tree's scale, for the tolerance
};

}  // namespace

Result<CsgSolid> compileCsg(const CsgTree& tree) {
  const std::string problem = csgTreeProblem(tree);
  if (!problem.empty()) return Error{problem};
  CsgSolid solid;
  solid.capacity = csgCapacityNeeded(tree);
  Compiler compiler(tree, solid);
  solid.bounds = compiler.emit(tree.root);
  const Bounds3& scale = compiler.finite_;
  // The tree's size sets what counts as a feature; its distance from the
  // origin sets how far apart rounding puts coincident surfaces.
  solid.tolerance =
      scale.empty() ? 0.0f
                    : kCsgRelativeTolerance * glm::length(scale.diagonal()) +
                          gammaBound(16) * maxComponent(glm::max(glm::abs(scale.lower), glm::abs(scale.upper)));
  return solid;
}

}  // namespace penumbra
