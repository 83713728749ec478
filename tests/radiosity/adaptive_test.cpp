// Adaptive subdivision: splits by hand-counted numbers, shared midpoints, the
// 2:1 rule, T-junction snapping, the element budget, and a refined Cornell box
// that still balances its energy.
#include <gtest/gtest.h>

#include <numeric>

#include "engine/scene_loader.h"
#include "radiosity/adaptive.h"
#include "radiosity/display.h"

namespace penumbra {
namespace {

/// The strip [0, 1] x [0, 1/nu] in z = 0 (facing +z) as one patch of nu square elements.
RadiosityMesh strip(int nu) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = 1.0 / nu + 1e-9;
  addPolygonPatch(mesh, {{0, 0, 0}, {1, 0, 0}, {1, 1.0 / nu, 0}, {0, 1.0 / nu, 0}}, 0, 0, limits);
  return mesh;
}

double totalArea(const RadiosityMesh& mesh) {
  double a = 0.0;
  for (const Element& e : mesh.elements) a += e.area;
  return a;
}

TEST(Adaptive, QuadSplitsIntoFourQuartersSharingACentre) {
  RadiosityMesh mesh = strip(1);
  ASSERT_EQ(mesh.size(), 1u);
  const std::uint32_t one[] = {0};
  const RefineReport r = splitElements(mesh, one);
  EXPECT_EQ(r.split, 1u);
  EXPECT_EQ(r.added, 3u);
  EXPECT_EQ(r.forced, 0u);
  ASSERT_EQ(mesh.size(), 4u);
  EXPECT_EQ(mesh.vertices.size(), 4u + 4u + 1u);  // four edge midpoints and the centre
  EXPECT_EQ(mesh.midpoints.size(), 4u);
  for (const Element& e : mesh.elements) {
    EXPECT_NEAR(e.area, 0.25, 1e-12);
    EXPECT_NEAR(e.normal.z, 1.0, 1e-12);
  }
  EXPECT_EQ(mesh.patches[0].elementCount, 4u);
  EXPECT_NEAR(mesh.elements[0].centroid.x, 0.25, 1e-12);
  EXPECT_NEAR(mesh.elements[0].centroid.y, 0.25, 1e-12);
}

TEST(Adaptive, TriangleSplitsIntoFourWithSharedMidpoints) {
  RadiosityMesh mesh;
  addPolygonPatch(mesh, {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}, 0, 0, MeshingLimits{});
  ASSERT_EQ(mesh.size(), 1u);
  const std::uint32_t one[] = {0};
  splitElements(mesh, one);
  ASSERT_EQ(mesh.size(), 4u);
  EXPECT_EQ(mesh.vertices.size(), 6u);
  for (const Element& e : mesh.elements) EXPECT_NEAR(e.area, 0.5, 1e-12);
}

TEST(Adaptive, SplitNeighboursShareTheirEdgeMidpoint) {
  RadiosityMesh mesh = strip(2);  // two elements of 0.5 x 0.5
  ASSERT_EQ(mesh.size(), 2u);
  ASSERT_EQ(mesh.vertices.size(), 6u);
  const std::uint32_t both[] = {0, 1};
  splitElements(mesh, both);
  EXPECT_EQ(mesh.size(), 8u);
  // 7 distinct edges get one midpoint each, plus two centres.
  EXPECT_EQ(mesh.vertices.size(), 6u + 7u + 2u);
  EXPECT_NEAR(totalArea(mesh), 0.5, 1e-12);
}

TEST(Adaptive, HangingVertexTakesTheMeanOfItsEdgeSoShadingIsContinuous) {
  RadiosityMesh mesh = strip(2);  // left [0, 0.5]^2, right [0.5, 1] x [0, 0.5]
  const std::uint32_t left[] = {0};
  splitElements(mesh, left);
  ASSERT_EQ(mesh.size(), 5u);  // the left one's four children, then the right one
  std::vector<DVec3> b(5, DVec3(1.0));
  b[4] = DVec3(3.0);
  const std::vector<DVec3> v = vertexRadiosity(mesh, b);
  // The shared edge runs x = 0.5 from y = 0 to 0.5. Its ends average a child
  // (area 1/16, B 1) and the right element (area 1/4, B 3): 13/5. The midpoint
  // (0.5, 0.25) touches only children (area mean 1) but hangs on the right
  // element's edge, so it takes the mean of the ends: 13/5.
  const double ends = (1.0 / 16 * 1 + 0.25 * 3) / (1.0 / 16 + 0.25);
  std::uint32_t hanging = 0;
  for (std::uint32_t i = 0; i < mesh.vertices.size(); ++i)
    if (glm::length(mesh.vertices[i] - DVec3(0.5, 0.25, 0)) < 1e-12) hanging = i;
  ASSERT_NE(hanging, 0u);
  EXPECT_NEAR(v[hanging].x, ends, 1e-12);
  // Both sides of the edge interpolate the same value there.
  const DVec3 p(0.5, 0.125, 0);
  const DVec3 fromRight = interpolateInElement(mesh, 4, p, v);
  std::size_t leftChild = 0;
  for (std::size_t e = 0; e < 4; ++e)
    if (mesh.elements[e].centroid.x > 0.25 && mesh.elements[e].centroid.y < 0.25) leftChild = e;
  const DVec3 fromLeft = interpolateInElement(mesh, leftChild, p, v);
  EXPECT_NEAR(fromRight.x, ends, 1e-12);
  EXPECT_NEAR(fromLeft.x, fromRight.x, 1e-12);
}

TEST(Adaptive, TwoToOneRuleForcesTheCoarseNeighbour) {
  RadiosityMesh mesh = strip(2);
  const std::uint32_t left[] = {0};
  splitElements(mesh, left);
  ASSERT_EQ(mesh.size(), 5u);
  // Split the child at the right element's edge again: its new midpoints would
  // hang two deep on the right element's edge, so the right element splits too.
  std::uint32_t child = 0;
  for (std::uint32_t e = 0; e < 4; ++e)
    if (mesh.elements[e].centroid.x > 0.25 && mesh.elements[e].centroid.y < 0.25) child = e;
  const std::uint32_t again[] = {child};
  const RefineReport r = splitElements(mesh, again);
  EXPECT_EQ(r.split, 2u);
  EXPECT_EQ(r.forced, 1u);
  EXPECT_EQ(mesh.size(), 5u + 6u);
  EXPECT_NEAR(totalArea(mesh), 0.5, 1e-12);
}

TEST(Adaptive, NeighbourContrastIsTheLargestLuminanceStep) {
  RadiosityMesh mesh = strip(3);
  ASSERT_EQ(mesh.size(), 3u);
  const std::vector<DVec3> b{DVec3(1.0), DVec3(2.0), DVec3(4.0)};
  const std::vector<double> c = neighbourContrast(mesh, b);
  EXPECT_NEAR(c[0], 1.0, 1e-12);
  EXPECT_NEAR(c[1], 2.0, 1e-12);
  EXPECT_NEAR(c[2], 2.0, 1e-12);
}

TEST(Adaptive, BudgetSplitsTheLargestContrastFirst) {
  RadiosityMesh mesh = strip(3);
  const std::vector<double> contrast{1.0, 3.0, 2.0};
  const RefineReport r = refineMesh(mesh, contrast, 0.5, 3 + 3);  // room for one split
  EXPECT_EQ(r.candidates, 3u);
  EXPECT_EQ(r.split, 1u);
  ASSERT_EQ(mesh.size(), 6u);
  // The middle element (x in [1/3, 2/3]) is the one split.
  for (std::size_t e = 1; e < 5; ++e) {
    EXPECT_GT(mesh.elements[e].centroid.x, 1.0 / 3);
    EXPECT_LT(mesh.elements[e].centroid.x, 2.0 / 3);
  }
}

TEST(Adaptive, RefinedCornellBoxStillBalancesItsEnergy) {
  Diagnostics diagnostics;
  Result<Scene> scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json", diagnostics);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  RadiosityOptions o;
  o.settings.maxElementArea = 20000;
  o.settings.formFactors = FormFactorKind::Analytic;
  o.settings.solver = SolverKind::GaussSeidel;
  o.settings.tolerance = 1e-9;
  o.settings.maxIterations = 10000;
  o.settings.adaptiveThreshold = 0.3;
  o.settings.adaptivePasses = 2;
  o.settings.maxElements = 500;
  o.keepMatrix = true;
  Result<RadiosityResult> r = solveRadiosity(scene.value(), o, diagnostics);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const double initial = r->stats.number("adaptive.initial_elements");
  const double added1 = r->stats.number("adaptive.pass1.added"), added2 = r->stats.number("adaptive.pass2.added");
  std::printf("  %g elements, passes added %g and %g: %zu\n", initial, added1, added2, r->mesh.size());
  EXPECT_GT(added1, 0.0);
  EXPECT_EQ(double(r->mesh.size()), initial + added1 + added2);
  EXPECT_LE(r->mesh.size(), 500u);
  EXPECT_EQ(r->stats.number("mesh.elements"), double(r->mesh.size()));
  // Refinement keeps every patch's area.
  for (const Patch& p : r->mesh.patches) {
    double a = 0.0;
    for (std::uint32_t e = p.firstElement; e < p.firstElement + p.elementCount; ++e) a += r->mesh.elements[e].area;
    EXPECT_NEAR(a, p.area, 1e-9 * p.area);
  }
  const EnergyBalance e = energyBalance(r->system, *r->formFactors, r->solution.radiosity);
  const auto total = [](const DVec3& v) { return v.x + v.y + v.z; };
  EXPECT_NEAR(total(e.emitted), 130.0 * 105.0 * kPi * 33.0, 1e-6 * total(e.emitted));
  EXPECT_LT(std::abs(total(e.emitted) - total(e.absorbed) - total(e.escaped)) / total(e.emitted), 1e-3);
}

}  // namespace
}  // namespace penumbra
