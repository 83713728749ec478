#pragma once
// CSG trees in the scene model: boolean solids as plain data, a flat array of
// nodes dispatched by tag (no virtual calls), so that csg/ can evaluate the
// same tree on the CPU and, flattened once more, in CUDA kernels.
//
// Operations: n-ary union and intersection, and difference (the first child
// minus all the others). Leaves: the analytic shapes of shape.h and the torus,
// each in its own space, and closed triangle meshes (held by the tree, so that
// it stays self-contained data). Every node carries worldFromNode, already composed
// down the tree (the parent's worldFromNode times the node's own transform),
// and optionally its own material; a leaf's surfaces take the material of the
// nearest node on its path to the root that names one, so a child's own
// material wins over its parents'.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "engine/mesh.h"
#include "engine/shape.h"
#include "engine/torus.h"
#include "engine/transform.h"

namespace penumbra {

using MaterialId = std::uint32_t;

/// The evaluator's fixed buffers (csg/): spans one list holds, and span lists
/// pending at once while the tree is combined bottom-up. Trees that could need
/// more are refused when the scene is loaded, never truncated while tracing.
inline constexpr int kCsgMaxSpans = 32;
inline constexpr int kCsgMaxPendingLists = 8;
inline constexpr std::uint32_t kCsgMaxLeaves = 0xFFFFu;  // leaf ids are 16 bits in the evaluator
/// The spans a mesh leaf is budgeted per ray (fewer for meshes of few
/// triangles: a closed mesh of T triangles gives at most T/2). A ray whose
/// line crosses a mesh in more separate spans has the extra ones merged into
/// its last, so a very non-convex mesh seen along an unlucky line fills in
/// between its far parts rather than overflowing the evaluator's lists.
inline constexpr int kCsgMeshLeafSpans = 8;

enum class CsgOp : std::uint8_t { Union, Intersection, Difference };
enum class CsgNodeKind : std::uint8_t { Operation, Shape, Torus, Mesh };

struct CsgNode {
  CsgNodeKind kind = CsgNodeKind::Operation;
  CsgOp op = CsgOp::Union;                       // operations
  Shape shape;                                   // CsgNodeKind::Shape, in the node's space
  Torus torus;                                   // CsgNodeKind::Torus, in the node's space
  std::uint32_t mesh = 0;                        // CsgNodeKind::Mesh: index into CsgTree::meshes, in the node's space
  std::uint32_t firstChild = 0;                  // operations: CsgTree::children[firstChild, + childCount)
  std::uint32_t childCount = 0;
  Transform worldFromNode;                       // composed down the tree
  std::optional<MaterialId> material;            // the node's own, if it names one
  std::string name;                              // for messages: the object's path in the file

  bool isLeaf() const { return kind != CsgNodeKind::Operation; }
};

struct CsgTree {
  std::string name;
  std::vector<CsgNode> nodes;
  std::vector<std::uint32_t> children;  // node indices, each operation's run contiguous
  std::vector<TriangleMesh> meshes;     // the mesh leaves' triangles, closed and wound outward
  std::uint32_t root = 0;

  // Building by hand (tests, tools): children first, then the operation over
  // them; the last operation added is the root unless root is set.
  std::uint32_t addShape(const Shape& shape, const Transform& worldFromNode = {},
                         std::optional<MaterialId> material = std::nullopt);
  std::uint32_t addTorus(const Torus& torus, const Transform& worldFromNode = {},
                         std::optional<MaterialId> material = std::nullopt);
  /// The mesh must be closed and consistently wound outward (closedMeshProblem, engine/mesh_solid.h).
  std::uint32_t addMesh(TriangleMesh mesh, const Transform& worldFromNode = {},
                        std::optional<MaterialId> material = std::nullopt);
  std::uint32_t addOperation(CsgOp op, std::initializer_list<std::uint32_t> operands,
                             std::optional<MaterialId> material = std::nullopt);
  std::uint32_t addOperation(CsgOp op, const std::vector<std::uint32_t>& operands,
                             std::optional<MaterialId> material = std::nullopt);
  /// Puts a transform on an inner node: t is applied after the subtree's own
  /// transforms (worldFromNode = t * worldFromNode for the node and all below it).
  void transformSubtree(std::uint32_t node, const Transform& t);

  const CsgNode& node(std::uint32_t i) const { return nodes[i]; }
  std::uint32_t child(const CsgNode& operation, std::uint32_t i) const { return children[operation.firstChild + i]; }
  std::size_t leafCount() const;
};

/// What evaluating a tree can take at worst, from its shape alone: spans in
/// one list (a shape gives 1, a torus 2, a mesh kCsgMeshLeafSpans or fewer; a union or difference at most the sum
/// of its operands', an intersection at most the sum less one per extra
/// operand) and span lists pending at once (children combined left to right
/// into the first: an operation holds its accumulator while the next child
/// is evaluated).
struct CsgCapacity {
  int spans = 0;
  int pendingLists = 0;
  int depth = 0;  // nodes on the longest root-to-leaf path
};
CsgCapacity csgCapacityNeeded(const CsgTree& tree);

/// The order in which an operation's children are evaluated: a union's or an
/// intersection's most demanding child first (so it holds no accumulator
/// while it is evaluated); a difference keeps its order, the first child first.
std::vector<std::uint32_t> csgOperandOrder(const CsgTree& tree, std::uint32_t operation,
                                           const std::vector<CsgCapacity>& capacities);
/// Every node's capacity (indexed like CsgTree::nodes), for csgOperandOrder.
std::vector<CsgCapacity> csgNodeCapacities(const CsgTree& tree);

/// The first reason the tree can not be evaluated, in words naming the node
/// and what would be right, or empty when it can: no nodes, an operation
/// without children, a difference of one child, a degenerate transform, a
/// leaf without a material, or more spans or depth than the evaluator holds.
std::string csgTreeProblem(const CsgTree& tree);

/// A leaf's box in its own space: infinite for a half-space.
Bounds3 csgLeafLocalBounds(const CsgTree& tree, const CsgNode& leaf);

/// The box of the node's solid in the tree's space, following the
/// operations: a union's is the union of its operands', an intersection's
/// their overlap, a difference's its first operand's. Infinite on the axes
/// where a half-space leaves it unbounded; empty where an intersection is.
Bounds3 csgNodeBounds(const CsgTree& tree, std::uint32_t node);
inline Bounds3 csgTreeBounds(const CsgTree& tree) {
  return tree.nodes.empty() ? Bounds3() : csgNodeBounds(tree, tree.root);
}
/// All bounded leaves' boxes together, in the tree's space: its scale.
Bounds3 csgFiniteLeafBounds(const CsgTree& tree);

/// The material of a leaf's surfaces: its own, or the nearest ancestor's.
std::vector<std::optional<MaterialId>> csgLeafMaterials(const CsgTree& tree);

}  // namespace penumbra
