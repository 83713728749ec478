#include "csg/csg_solid.h"

#include <algorithm>

#include "engine/shape_intersect.h"

namespace penumbra {

namespace {

bool isBounded(const Bounds3& b) { return isFinite(b.lower) && isFinite(b.upper); }

class Compiler {
 public:
  Compiler(const CsgTree& tree, CsgSolid& solid)
      : tree_(tree), solid_(solid), materials_(csgLeafMaterials(tree)), capacities_(csgNodeCapacities(tree)) {}

  /// Emits the node's program.
  void emit(std::uint32_t index) {
    const CsgNode& n = tree_.node(index);
    if (n.isLeaf()) {
      emitLeaf(index);
      return;
    }
    const std::vector<std::uint32_t> order = csgOperandOrder(tree_, index, capacities_);
    const CsgStep step = n.op == CsgOp::Union          ? CsgStep::Union
                         : n.op == CsgOp::Intersection ? CsgStep::Intersection
                                                       : CsgStep::Difference;
    emit(order[0]);
    for (std::size_t i = 1; i < order.size(); ++i) {
      emit(order[i]);
      solid_.program.push_back({step, 0});
    }
  }

 private:
  void emitLeaf(std::uint32_t index) {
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
    leaf.mesh = 0;
    if (n.kind == CsgNodeKind::Mesh) {
      leaf.mesh = std::uint32_t(solid_.meshes.size());
      solid_.meshes.push_back(buildCsgMeshLeaf(tree_.meshes[n.mesh], capacities_[index].spans));
    }
    leaf.bounded = isBounded(csgLeafLocalBounds(tree_, n));
    leaf.worldBounds = csgNodeBounds(tree_, index);
    solid_.program.push_back({CsgStep::PushLeaf, std::uint16_t(solid_.leaves.size())});
    solid_.leaves.push_back(leaf);
  }

  const CsgTree& tree_;
  CsgSolid& solid_;
  std::vector<std::optional<MaterialId>> materials_;
  std::vector<CsgCapacity> capacities_;
};

}  // namespace

Result<CsgSolid> compileCsg(const CsgTree& tree) {
  const std::string problem = csgTreeProblem(tree);
  if (!problem.empty()) return Error{problem};
  CsgSolid solid;
  solid.capacity = csgCapacityNeeded(tree);
  Compiler(tree, solid).emit(tree.root);
  solid.bounds = csgTreeBounds(tree);
  const Bounds3 scale = csgFiniteLeafBounds(tree);
  // The tree's size sets what counts as a feature; its distance from the
  // origin sets how far apart rounding puts coincident surfaces.
  solid.tolerance =
      scale.empty() ? 0.0f
                    : kCsgRelativeTolerance * glm::length(scale.diagonal()) +
                          gammaBound(16) * maxComponent(glm::max(glm::abs(scale.lower), glm::abs(scale.upper)));
  return solid;
}

}  // namespace penumbra
