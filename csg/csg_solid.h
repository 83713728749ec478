#pragma once
// A CsgTree compiled for evaluation: its leaves in flat records with both
// transforms precomputed and their resolved material, and the tree as a
// postfix program over a stack of span lists ("push leaf i", "combine the
// top two by op"). An n-ary operation becomes one combine per extra operand,
// applied as soon as that operand is ready, so evaluating needs no recursion
// and at most CsgCapacity::pendingLists lists at once.
#include <cstdint>
#include <vector>

#include "csg/mesh_leaf.h"
#include "engine/csg_tree.h"
#include "engine/status.h"

namespace penumbra {

struct CsgLeaf {
  Transform worldFromLeaf;  // "world" is the tree's space: the space its root's worldFromNode maps to
  Transform leafFromWorld;
  Shape shape;
  Torus torus;
  std::uint32_t mesh;  // CsgNodeKind::Mesh: index into CsgSolid::meshes
  CsgNodeKind kind;
  bool identity;  // worldFromLeaf is the identity: skip moving the ray
  bool bounded;          // false for half-spaces
  Bounds3 worldBounds;   // infinite for half-spaces
  MaterialId material;
  std::uint32_t node;  // index into CsgTree::nodes
};

enum class CsgStep : std::uint8_t { PushLeaf, Union, Intersection, Difference };

struct CsgInstruction {  // 4 bytes
  CsgStep step;
  std::uint16_t leaf;  // for PushLeaf
};

struct CsgSolid {
  std::vector<CsgLeaf> leaves;
  std::vector<CsgInstruction> program;
  std::vector<CsgMeshLeaf> meshes;  // the mesh leaves' triangles and BVHs
  /// The solid's box, following the operations: a union's is the union of
  /// its operands', an intersection's their overlap, a difference's its first
  /// operand's. Infinite on the axes where a half-space leaves it unbounded.
  Bounds3 bounds;
  /// Crossings closer than this (tree units) are one crossing; see csg_spans.h.
  float tolerance = 0.0f;
  CsgCapacity capacity;
};

/// Relative to the tree's size: far above float rounding of coordinates
/// (1e-7), far below any feature one would model.
inline constexpr float kCsgRelativeTolerance = 1e-5f;

/// Fails with csgTreeProblem()'s message for trees that can not be evaluated.
Result<CsgSolid> compileCsg(const CsgTree& tree);

}  // namespace penumbra
