// Closed triangle meshes as CSG leaves: spans against hand-computed
// intervals (through shared edges and vertices, where robustness matters),
// inside/outside by the winding number, and volumes against closed forms.
#include "csg/mesh_leaf.h"

#include <gtest/gtest.h>

#include <cmath>

#include "csg/csg_intersect.h"
#include "csg/csg_mesh.h"
#include "csg/csg_test_trees.h"
#include "csg/mesh_checks.h"
#include "csg/test_meshes.h"
#include "engine/rng.h"

namespace penumbra::csg_test {
namespace {

constexpr float kTol = 1e-5f;

CsgSpanList spansOf(const CsgSolid& solid, const Ray& ray) {
  CsgSpanList spans;
  csgSpans(solid, ray, spans);
  return spans;
}

CsgSolid meshCube(const Transform& t = {}) {
  CsgTree tree;
  tree.name = "mesh cube";
  tree.addOperation(CsgOp::Union, {tree.addMesh(meshBox(Vec3(-1.0f), Vec3(1.0f)), t, 0)});
  return compiled(tree);
}

TEST(CsgMeshLeaf, AxisRayThroughSharedDiagonalsGivesOneSpan) {
  // Through the centres of the -z and +z faces, exactly on the edge their two triangles share.
  const CsgSpanList s = spansOf(meshCube(), Ray{Vec3(0, 0, -3), 0.0f, Vec3(0, 0, 1), kInfinity});
  ASSERT_EQ(s.count, 1);
  EXPECT_NEAR(s.spans[0].enter.t, 2.0f, kTol);
  EXPECT_NEAR(s.spans[0].exit.t, 4.0f, kTol);
}

TEST(CsgMeshLeaf, DiagonalRayThroughCornersGivesOneSpan) {
  // Enters at the corner (-1,-1,-1), where six triangles meet, and leaves at (1,1,1).
  const CsgSpanList s = spansOf(meshCube(), Ray{Vec3(-2.0f), 0.0f, Vec3(1.0f), kInfinity});
  ASSERT_EQ(s.count, 1);
  EXPECT_NEAR(s.spans[0].enter.t, 1.0f, kTol);
  EXPECT_NEAR(s.spans[0].exit.t, 3.0f, kTol);
}

TEST(CsgMeshLeaf, RayThroughOctahedronVerticesAndTangentAtOne) {
  CsgTree tree;
  tree.addOperation(CsgOp::Union, {tree.addMesh(meshOctahedron(1.0f), {}, 0)});
  const CsgSolid solid = compiled(tree);
  const CsgSpanList through = spansOf(solid, Ray{Vec3(-5, 0, 0), 0.0f, Vec3(2, 0, 0), kInfinity});
  ASSERT_EQ(through.count, 1);
  EXPECT_NEAR(through.spans[0].enter.t, 2.0f, kTol);  // x = -1, in units of the direction's length 2
  EXPECT_NEAR(through.spans[0].exit.t, 3.0f, kTol);
  // The line x = 1, z = 0 touches only the vertex (1, 0, 0): two of its faces
  // are entered there and two left, so it never gets inside.
  const CsgSpanList touch = spansOf(solid, Ray{Vec3(1, -3, 0), 0.0f, Vec3(0, 1, 0), kInfinity});
  EXPECT_EQ(touch.count, 0);
}

TEST(CsgMeshLeaf, RayStartingInsideHitsTheExit) {
  const CsgSolid solid = meshCube(Transform::translate(Vec3(5, 0, 0)));
  CsgHit hit;
  ASSERT_TRUE(intersectCsg(solid, Ray{Vec3(5.25f, 0.1f, 0.2f), 0.0f, Vec3(1, 0, 0), kInfinity}, hit));
  EXPECT_NEAR(hit.t, 0.75f, kTol);
  const CsgSurface surface = csgSurface(solid, Ray{Vec3(5.25f, 0.1f, 0.2f), 0.0f, Vec3(1, 0, 0), kInfinity}, hit);
  const Vec3 n = csgNormal(solid, surface);
  EXPECT_NEAR(n.x, 1.0f, 1e-6f);
  EXPECT_NEAR(surface.local.p.x, 1.0f, kTol);  // in the leaf's space
  EXPECT_NEAR(surface.local.p.y, 0.1f, kTol);
}

TEST(CsgMeshLeaf, MeshCubeMinusSphereHandComputedIntervals) {
  // [-1, 1]^3 as a mesh minus the sphere of radius 1/2 about the origin.
  CsgTree tree;
  tree.addOperation(CsgOp::Difference, {tree.addMesh(meshBox(Vec3(-1.0f), Vec3(1.0f)), {}, 0),
                                        tree.addShape(Sphere{Vec3(0.0f), 0.5f}, {}, 1)});
  const CsgSolid solid = compiled(tree);
  const Ray ray{Vec3(-3, 0, 0), 0.0f, Vec3(1, 0, 0), kInfinity};
  const CsgSpanList s = spansOf(solid, ray);
  ASSERT_EQ(s.count, 2);
  EXPECT_NEAR(s.spans[0].enter.t, 2.0f, kTol);
  EXPECT_NEAR(s.spans[0].exit.t, 2.5f, kTol);
  EXPECT_NEAR(s.spans[1].enter.t, 3.5f, kTol);
  EXPECT_NEAR(s.spans[1].exit.t, 4.0f, kTol);
  EXPECT_EQ(s.spans[0].exit.flipped, 1);  // the cavity's wall is the sphere seen from outside it

  // From the centre of the cavity the first surface is the sphere, facing inwards.
  CsgHit hit;
  const Ray fromCentre{Vec3(0.0f), 0.0f, Vec3(0, 1, 0), kInfinity};
  ASSERT_TRUE(intersectCsg(solid, fromCentre, hit));
  EXPECT_NEAR(hit.t, 0.5f, kTol);
  EXPECT_TRUE(hit.flipped);
  EXPECT_NEAR(csgNormal(solid, csgSurface(solid, fromCentre, hit)).y, -1.0f, 1e-5f);
  // An oblique ray at y = z = 0.7 misses the cavity: one span across the cube's x extent.
  const CsgSpanList past = spansOf(solid, Ray{Vec3(-3, 0.7f, 0.7f), 0.0f, Vec3(1, 0, 0), kInfinity});
  ASSERT_EQ(past.count, 1);
  EXPECT_NEAR(past.spans[0].exit.t - past.spans[0].enter.t, 2.0f, kTol);
}

TEST(CsgMeshLeaf, UnionWithTouchingAnalyticBoxHasNoInternalFace) {
  CsgTree tree;
  tree.addOperation(CsgOp::Union, {tree.addMesh(meshBox(Vec3(-1.0f), Vec3(1.0f)), {}, 0),
                                   tree.addShape(Box{Vec3(1, -1, -1), Vec3(3, 1, 1)}, {}, 1)});
  const CsgSpanList s = spansOf(compiled(tree), Ray{Vec3(-3, 0.3f, -0.2f), 0.0f, Vec3(1, 0, 0), kInfinity});
  ASSERT_EQ(s.count, 1);
  EXPECT_NEAR(s.spans[0].enter.t, 2.0f, kTol);
  EXPECT_NEAR(s.spans[0].exit.t, 6.0f, kTol);
}

TEST(CsgMeshLeaf, AgreesWithTheAnalyticBoxOnRandomRays) {
  // Rotated, so that rays meet edges and corners at every angle.
  const Transform t = Transform::translate(Vec3(0.3f, -0.2f, 0.1f)) * Transform::rotate(0.7f, Vec3(1, 2, 3));
  CsgTree meshTree, boxTree;
  meshTree.addOperation(CsgOp::Union, {meshTree.addMesh(meshBox(Vec3(-1.0f), Vec3(1.0f)), t, 0)});
  boxTree.addOperation(CsgOp::Union, {boxTree.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}, t, 0)});
  const CsgSolid mesh = compiled(meshTree), box = compiled(boxTree);
  Pcg32 rng(7, 3);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 from = 4.0f * glm::normalize(Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) - 0.5f);
    const Vec3 to = 1.6f * (Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) - 0.5f) * 2.0f;
    const Ray ray{from, 0.0f, to - from, kInfinity};
    const CsgSpanList a = spansOf(mesh, ray), b = spansOf(box, ray);
    ASSERT_EQ(a.count, b.count) << "ray " << i;
    if (a.count == 0) continue;
    ++hits;
    EXPECT_NEAR(a.spans[0].enter.t, b.spans[0].enter.t, 1e-4f) << "ray " << i;
    EXPECT_NEAR(a.spans[0].exit.t, b.spans[0].exit.t, 1e-4f) << "ray " << i;
  }
  EXPECT_GT(hits, 500);
}

TEST(CsgMeshLeaf, WindingNumberIsOneInsideAndZeroOutside) {
  const CsgMeshLeaf leaf = buildCsgMeshLeaf(meshBox(Vec3(-1.0f), Vec3(1.0f)), 1);
  EXPECT_NEAR(csgMeshWindingNumber(leaf, Vec3(0.2f, -0.3f, 0.9f)), 1.0, 1e-9);
  EXPECT_NEAR(csgMeshWindingNumber(leaf, Vec3(1.2f, 0.0f, 0.0f)), 0.0, 1e-9);
  EXPECT_NEAR(csgMeshWindingNumber(leaf, Vec3(0.999f, 0.3f, 0.2f)), 1.0, 1e-6);  // near a face, either side
  EXPECT_NEAR(csgMeshWindingNumber(leaf, Vec3(1.001f, 0.3f, 0.2f)), 0.0, 1e-6);
}

TEST(CsgMeshLeaf, VolumeOfMeshCubeMinusSphereBySampling) {
  // [-1, 1]^3 minus the sphere of radius 0.6 about (0.2, 0, 0): 8 - 4/3 pi 0.6^3.
  CsgTree tree;
  tree.addOperation(CsgOp::Difference, {tree.addMesh(meshBox(Vec3(-1.0f), Vec3(1.0f)), {}, 0),
                                        tree.addShape(Sphere{Vec3(0.2f, 0, 0), 0.6f}, {}, 1)});
  const CsgSolid solid = compiled(tree);
  const double expected = 8.0 - sphereVolume(0.6);

  // Inside/outside at the centres of a 40^3 grid over the cube (aligned
  // with it, so that only the sphere's boundary is sampled).
  constexpr int n = 40;
  const double cell = 2.0 / n;
  int inside = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        inside += insideCsg(solid, Vec3(float(-1.0 + (i + 0.5) * cell), float(-1.0 + (j + 0.5) * cell),
                                        float(-1.0 + (k + 0.5) * cell)))
                      ? 1
                      : 0;
  EXPECT_NEAR(inside * cell * cell * cell, expected, 0.01 * expected);

  // The same volume from the spans of parallel rays (their lengths times the cell area).
  double fromSpans = 0.0;
  constexpr int m = 200;
  const double side = 2.0 / m;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const Ray ray{Vec3(float(-1.0 + (i + 0.5) * side), float(-1.0 + (j + 0.5) * side), -3.0f), 0.0f,
                    Vec3(0, 0, 1), kInfinity};
      const CsgSpanList s = spansOf(solid, ray);
      for (int k = 0; k < s.count; ++k) fromSpans += double(s.spans[k].exit.t - s.spans[k].enter.t) * side * side;
    }
  EXPECT_NEAR(fromSpans, expected, 0.002 * expected);
}

TEST(CsgMeshLeaf, PolygonalBooleanOfMeshCubeMinusSphere) {
  // The cavity lies wholly inside: area 24 + 4 pi r^2, volume 8 - 4/3 pi r^3,
  // the sphere's part inscribed within the tolerance (so from below).
  CsgTree tree;
  tree.name = "mesh cube minus sphere";
  tree.addOperation(CsgOp::Difference, {tree.addMesh(meshBox(Vec3(-1.0f), Vec3(1.0f)), {}, 0),
                                        tree.addShape(Sphere{Vec3(0.1f, 0, 0), 0.5f}, {}, 1)});
  const double tolerance = 2e-3;
  const Result<TriangleMesh> mesh = csgMesh(tree, tolerance);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  std::string why;
  EXPECT_TRUE(isClosedAndOriented(mesh.value(), &why)) << why;
  const double sphereArea = 4.0 * kPiD * 0.25;
  // An inscribed facet within tolerance t of a sphere of radius r loses at most a fraction 2t/r of its area.
  EXPECT_NEAR(meshArea(mesh.value()), 24.0 + sphereArea * (1.0 - tolerance / 0.5), sphereArea * tolerance / 0.5);
  EXPECT_NEAR(meshVolume(mesh.value()), 8.0 - sphereVolume(0.5), sphereVolume(0.5) * 3.0 * tolerance / 0.5);
  // The cube's faces keep the mesh leaf's material, the cavity the sphere's.
  int cavity = 0;
  for (std::uint32_t m : mesh.value().faceMaterials) cavity += m == 1 ? 1 : 0;
  EXPECT_GT(cavity, 100);
  EXPECT_LT(std::size_t(cavity), mesh.value().faceMaterials.size());
}

TEST(CsgMeshLeaf, CapacityIsBudgetedFromTheTriangleCount) {
  CsgTree tree;
  tree.addOperation(CsgOp::Union, {tree.addMesh(meshBox(Vec3(-1.0f), Vec3(1.0f)), {}, 0),
                                   tree.addShape(Sphere{Vec3(0.0f), 1.0f}, {}, 0)});
  // 12 triangles: at most 6 spans, within the leaf budget of 8; plus the sphere's 1.
  EXPECT_EQ(csgCapacityNeeded(tree).spans, 7);
  EXPECT_EQ(tree.leafCount(), 2u);
}

}  // namespace
}  // namespace penumbra::csg_test
