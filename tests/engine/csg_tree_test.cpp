#include "engine/csg_tree.h"

#include <gtest/gtest.h>

namespace penumbra {
namespace {

const Shape kUnitSphere = Sphere{Vec3(0.0f), 1.0f};

TEST(CsgTree, CapacityOfEachOperation) {
  CsgTree u;
  u.addOperation(CsgOp::Union, {u.addShape(kUnitSphere, {}, 0), u.addShape(kUnitSphere, {}, 0),
                                u.addShape(kUnitSphere, {}, 0)});
  EXPECT_EQ(csgCapacityNeeded(u).spans, 3);
  EXPECT_EQ(csgCapacityNeeded(u).pendingLists, 2);
  EXPECT_EQ(csgCapacityNeeded(u).depth, 2);

  CsgTree i;
  i.addOperation(CsgOp::Intersection, {i.addShape(kUnitSphere, {}, 0), i.addTorus(Torus{}, {}, 0),
                                       i.addShape(kUnitSphere, {}, 0)});
  EXPECT_EQ(csgCapacityNeeded(i).spans, 2);  // 1 + 2 - 1, then + 1 - 1

  CsgTree d;
  d.addOperation(CsgOp::Difference, {d.addTorus(Torus{}, {}, 0), d.addShape(kUnitSphere, {}, 0)});
  EXPECT_EQ(csgCapacityNeeded(d).spans, 3);
}

TEST(CsgTree, DeepOperandIsEvaluatedFirst) {
  // union(leaf, union(leaf, union(leaf, leaf))): in the written order every
  // level would hold one more list; evaluated deepest first it holds two.
  CsgTree t;
  std::uint32_t inner = t.addOperation(CsgOp::Union, {t.addShape(kUnitSphere, {}, 0), t.addShape(kUnitSphere, {}, 0)});
  inner = t.addOperation(CsgOp::Union, {t.addShape(kUnitSphere, {}, 0), inner});
  inner = t.addOperation(CsgOp::Union, {t.addShape(kUnitSphere, {}, 0), inner});
  EXPECT_EQ(csgCapacityNeeded(t).pendingLists, 2);
  EXPECT_EQ(csgCapacityNeeded(t).depth, 4);
  const std::vector<std::uint32_t> order = csgOperandOrder(t, t.root, csgNodeCapacities(t));
  ASSERT_EQ(order.size(), 2u);
  EXPECT_FALSE(t.node(order[0]).isLeaf());
}

TEST(CsgTree, DifferenceKeepsItsFirstOperand) {
  CsgTree t;
  const std::uint32_t a = t.addShape(kUnitSphere, {}, 0);
  const std::uint32_t inner = t.addOperation(CsgOp::Union, {t.addShape(kUnitSphere, {}, 0), t.addShape(kUnitSphere, {}, 0)});
  t.addOperation(CsgOp::Difference, {a, inner});
  const std::vector<std::uint32_t> order = csgOperandOrder(t, t.root, csgNodeCapacities(t));
  EXPECT_EQ(order[0], a);
  EXPECT_EQ(csgCapacityNeeded(t).pendingLists, 3);
}

TEST(CsgTree, ProblemsAreNamed) {
  CsgTree empty;
  empty.name = "objects[2]";
  EXPECT_NE(csgTreeProblem(empty).find("empty"), std::string::npos);

  CsgTree single;
  single.addOperation(CsgOp::Difference, {single.addShape(kUnitSphere, {}, 0)});
  EXPECT_NE(csgTreeProblem(single).find("at least two children"), std::string::npos);

  CsgTree childless;
  childless.addOperation(CsgOp::Union, std::vector<std::uint32_t>{});
  EXPECT_NE(csgTreeProblem(childless).find("no children"), std::string::npos);

  CsgTree unpainted;
  unpainted.addOperation(CsgOp::Union, {unpainted.addShape(kUnitSphere)});
  EXPECT_NE(csgTreeProblem(unpainted).find("no material"), std::string::npos);

  CsgTree flat;
  flat.addOperation(CsgOp::Union, {flat.addShape(kUnitSphere, Transform::scale(Vec3(1, 0, 1)), 0)});
  EXPECT_NE(csgTreeProblem(flat).find("degenerate"), std::string::npos);

  CsgTree fine;
  fine.addOperation(CsgOp::Difference, {fine.addShape(kUnitSphere, {}, 0), fine.addShape(kUnitSphere, {}, 1)});
  EXPECT_EQ(csgTreeProblem(fine), "");
}

TEST(CsgTree, TooManySpansIsRefused) {
  CsgTree t;
  std::vector<std::uint32_t> leaves;
  for (int i = 0; i <= kCsgMaxSpans; ++i) leaves.push_back(t.addShape(kUnitSphere, {}, 0));
  t.addOperation(CsgOp::Union, leaves);
  EXPECT_EQ(csgCapacityNeeded(t).spans, kCsgMaxSpans + 1);
  EXPECT_NE(csgTreeProblem(t).find("spans"), std::string::npos);
  // The same leaves intersected can cross the ray only once.
  t.nodes[t.root].op = CsgOp::Intersection;
  EXPECT_EQ(csgTreeProblem(t), "");
}

TEST(CsgTree, TooManyPendingListsIsRefused) {
  // A difference nested in its subtracted operands cannot be reordered.
  CsgTree t;
  std::uint32_t node = t.addShape(kUnitSphere, {}, 0);
  for (int level = 0; level < kCsgMaxPendingLists; ++level)
    node = t.addOperation(CsgOp::Difference, {t.addShape(kUnitSphere, {}, 0), node});
  EXPECT_EQ(csgCapacityNeeded(t).pendingLists, kCsgMaxPendingLists + 1);
  EXPECT_NE(csgTreeProblem(t).find("span lists"), std::string::npos);
}

TEST(CsgTree, TransformOnInnerNodeComposes) {
  CsgTree t;
  const std::uint32_t leaf = t.addShape(kUnitSphere, Transform::translate(Vec3(1, 0, 0)), 0);
  const std::uint32_t inner = t.addOperation(CsgOp::Union, {leaf});
  t.addOperation(CsgOp::Union, {inner});
  t.transformSubtree(inner, Transform::scale(Vec3(2.0f)));
  t.transformSubtree(t.root, Transform::translate(Vec3(0, 5, 0)));
  // world = translate(0,5,0) * scale(2) * translate(1,0,0): the origin goes to (2, 5, 0).
  const Vec3 p = t.node(leaf).worldFromNode.point(Vec3(0.0f));
  EXPECT_FLOAT_EQ(p.x, 2.0f);
  EXPECT_FLOAT_EQ(p.y, 5.0f);
  EXPECT_FLOAT_EQ(t.node(leaf).worldFromNode.vector(Vec3(1, 0, 0)).x, 2.0f);
  EXPECT_FLOAT_EQ(t.node(inner).worldFromNode.point(Vec3(0.0f)).y, 5.0f);
}

TEST(CsgTree, ChildMaterialWins) {
  CsgTree t;
  const std::uint32_t own = t.addShape(kUnitSphere, {}, 7);
  const std::uint32_t inherits = t.addShape(kUnitSphere);
  const std::uint32_t inner = t.addOperation(CsgOp::Union, {own, inherits}, 3);
  const std::uint32_t bare = t.addShape(kUnitSphere);
  t.addOperation(CsgOp::Difference, {inner, bare}, 1);
  const auto materials = csgLeafMaterials(t);
  EXPECT_EQ(materials[own], 7u);
  EXPECT_EQ(materials[inherits], 3u);
  EXPECT_EQ(materials[bare], 1u);
}

}  // namespace
}  // namespace penumbra
