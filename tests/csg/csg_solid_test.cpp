#include "csg/csg_solid.h"

#include <gtest/gtest.h>

#include "csg/csg_intersect.h"
#include "csg_test_trees.h"
#include "engine/rng.h"

namespace penumbra {
namespace {

using namespace csg_test;

/// Volume by jittered inside/outside sampling of the solid's box.
double sampledVolume(const CsgSolid& solid, const Bounds3& box, int perAxis) {
  Pcg32 rng(3, 4);
  const Vec3 size = box.diagonal();
  std::int64_t inside = 0;
  for (int i = 0; i < perAxis; ++i)
    for (int j = 0; j < perAxis; ++j)
      for (int k = 0; k < perAxis; ++k) {
        const Vec3 u((i + rng.nextFloat()) / perAxis, (j + rng.nextFloat()) / perAxis, (k + rng.nextFloat()) / perAxis);
        inside += insideCsg(solid, box.lower + u * size) ? 1 : 0;
      }
  return double(inside) / (double(perAxis) * perAxis * perAxis) * double(size.x) * size.y * size.z;
}

/// Volume by integrating the span lengths of parallel rays over a grid: checks the ray casting.
double tracedVolume(const CsgSolid& solid, const Bounds3& box, int perAxis) {
  const Vec3 size = box.diagonal();
  double volume = 0.0;
  for (int i = 0; i < perAxis; ++i)
    for (int j = 0; j < perAxis; ++j) {
      const Vec3 o(box.lower.x + size.x * (i + 0.5f) / perAxis, box.lower.y + size.y * (j + 0.5f) / perAxis,
                   box.lower.z - 1.0f);
      CsgSpanList spans;
      csgSpans(solid, Ray{o, 0.0f, Vec3(0, 0, 1), kInfinity}, spans);
      for (int s = 0; s < spans.count; ++s) volume += double(spans.spans[s].exit.t) - spans.spans[s].enter.t;
    }
  return volume * size.x * size.y / (double(perAxis) * perAxis);
}

void expectVolume(const CsgTree& tree, double expected, const char* what) {
  const CsgSolid solid = compiled(tree);
  ASSERT_FALSE(solid.bounds.empty()) << what;
  EXPECT_NEAR(sampledVolume(solid, solid.bounds, 80), expected, 0.01 * expected) << what << " (inside tests)";
  EXPECT_NEAR(tracedVolume(solid, solid.bounds, 300), expected, 0.005 * expected) << what << " (ray spans)";
}

TEST(CsgVolume, EachOperationMatchesItsClosedForm) {
  const double lens = lensVolume(1.0, kSeparation);
  expectVolume(twoSpheres(CsgOp::Union), 2.0 * sphereVolume(1.0) - lens, "union");
  expectVolume(twoSpheres(CsgOp::Intersection), lens, "intersection");
  expectVolume(twoSpheres(CsgOp::Difference), sphereVolume(1.0) - lens, "difference");
}

TEST(CsgVolume, BoxWithSphericalCavityAndTorus) {
  CsgTree cavity;
  cavity.addOperation(CsgOp::Difference, {cavity.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}, {}, 0),
                                          cavity.addShape(Sphere{Vec3(0.0f), 0.5f}, {}, 0)});
  expectVolume(cavity, 8.0 - sphereVolume(0.5), "box minus sphere");

  CsgTree ring;
  ring.addOperation(CsgOp::Union, {ring.addTorus(Torus{2.0f, 0.5f}, Transform::rotate(0.6f, Vec3(1, 0, 0)), 0)});
  expectVolume(ring, 2.0 * kPiD * kPiD * 2.0 * 0.25, "torus");  // 2 pi^2 R r^2
}

TEST(CsgVolume, NaryOperations) {
  // Three unit cubes in a row overlapping by half: 1 + 0.5 + 0.5 = 2; their
  // common part is empty, and the first minus the others keeps x in [0, 0.5].
  const auto cubes = [](CsgOp op) {
    CsgTree t;
    t.addOperation(op, {t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, 0),
                        t.addShape(Box{Vec3(0.5f, 0, 0), Vec3(1.5f, 1, 1)}, {}, 0),
                        t.addShape(Box{Vec3(1.0f, 0, 0), Vec3(2.0f, 1, 1)}, {}, 0)});
    return t;
  };
  expectVolume(cubes(CsgOp::Union), 2.0, "union of three");
  expectVolume(cubes(CsgOp::Difference), 0.5, "difference of three");
  const CsgSolid common = compiled(cubes(CsgOp::Intersection));
  EXPECT_TRUE(common.bounds.empty() || common.bounds.diagonal().x <= 0.0f);  // [1, 1] wide at most
}

TEST(CsgSolid, BoundsFollowTheOperation) {
  const CsgSolid u = compiled(twoSpheres(CsgOp::Union));
  EXPECT_NEAR(u.bounds.lower.x, -1.0f, 1e-4f);
  EXPECT_NEAR(u.bounds.upper.x, 2.5f, 1e-4f);
  const CsgSolid i = compiled(twoSpheres(CsgOp::Intersection));
  EXPECT_NEAR(i.bounds.lower.x, 0.5f, 1e-4f);
  EXPECT_NEAR(i.bounds.upper.x, 1.0f, 1e-4f);
  const CsgSolid d = compiled(twoSpheres(CsgOp::Difference));
  EXPECT_NEAR(d.bounds.lower.x, -1.0f, 1e-4f);
  EXPECT_NEAR(d.bounds.upper.x, 1.0f, 1e-4f);
}

TEST(CsgSolid, ProgramIsPostfixWithOneCombinePerExtraOperand) {
  CsgTree t;
  t.addOperation(CsgOp::Union, {t.addShape(Sphere{}, {}, 0), t.addShape(Sphere{}, {}, 0), t.addShape(Sphere{}, {}, 0)});
  const CsgSolid s = compiled(t);
  ASSERT_EQ(s.program.size(), 5u);
  EXPECT_EQ(s.program[0].step, CsgStep::PushLeaf);
  EXPECT_EQ(s.program[1].step, CsgStep::PushLeaf);
  EXPECT_EQ(s.program[2].step, CsgStep::Union);
  EXPECT_EQ(s.program[3].step, CsgStep::PushLeaf);
  EXPECT_EQ(s.program[4].step, CsgStep::Union);
  EXPECT_EQ(s.leaves.size(), 3u);
}

TEST(CsgSolid, UnevaluableTreesAreRefused) {
  CsgTree t;
  t.name = "objects[4]";
  t.addOperation(CsgOp::Difference, {t.addShape(Sphere{}, {}, 0)});
  const Result<CsgSolid> r = compileCsg(t);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("difference"), std::string::npos);
}

}  // namespace
}  // namespace penumbra
