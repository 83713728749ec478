// The analytic method against Howell's catalog at its extremes, one element
// per patch (no subdivision to hide an error): parallel opposed rectangles
// (C-11), perpendicular rectangles with a common edge (C-14) and touching at a
// corner only, coaxial disks as polygons (C-41's configuration; the reference
// is the brute-force factor of the same polygons, since the catalog's is the
// disks'), cube faces and the closed cube, and the closed furnace solved with
// analytic factors. Separations 0.01 to 100 times the size, aspect ratios
// 0.01 to 100. The goal is 1e-4 relative everywhere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "brute_force_form_factor.h"
#include "radiosity/form_factors.h"
#include "radiosity/mesher.h"
#include "radiosity/solver.h"
#include "test_meshes.h"
#include "view_factors.h"

namespace penumbra {
namespace {

constexpr double kGoal = 1e-4;

/// F from patch 0 to patch 1 and from 1 to 0, each patch unsplit: one element
/// for a quad, the mesher's fan triangles for a polygon of more corners.
std::pair<double, double> analyticPair(const std::vector<DVec3>& a, const std::vector<DVec3>& b) {
  RadiosityMesh mesh;
  addPolygonPatch(mesh, a, 0, 0, MeshingLimits{});
  addPolygonPatch(mesh, b, 0, 1, MeshingLimits{});
  if (a.size() == 4 && b.size() == 4) {
    EXPECT_EQ(mesh.size(), 2u);
  }
  Result<std::unique_ptr<FormFactorMethod>> method = makeFormFactorMethod(FormFactorKind::Analytic, mesh, {});
  EXPECT_TRUE(method.ok());
  FormFactorCounters counters;
  const FormFactorMatrix f = computeFormFactorMatrix(*method.value(), mesh.size(), counters);
  return {patchFormFactor(mesh, f, 0, 1), patchFormFactor(mesh, f, 1, 0)};
}

double worst = 0.0;

void expectRelative(double got, double exact, const std::string& what) {
  const double error = std::abs(got - exact) / exact;
  worst = std::max(worst, error);
  EXPECT_LT(error, kGoal) << what << ": exact " << exact << ", got " << got;
}

std::vector<DVec3> floorRect(double a, double b) { return {{0, 0, 0}, {a, 0, 0}, {a, b, 0}, {0, b, 0}}; }
std::vector<DVec3> ceilingRect(double a, double b, double c) { return {{0, 0, c}, {0, b, c}, {a, b, c}, {a, 0, c}}; }
/// In the plane y = 0 over x in [x0, x0 + l], z in [0, h], facing +y.
std::vector<DVec3> wall(double x0, double l, double h) {
  return {{x0, 0, 0}, {x0, 0, h}, {x0 + l, 0, h}, {x0 + l, 0, 0}};
}

const double kScales[] = {0.01, 0.1, 1.0, 10.0, 100.0};

TEST(FormFactorCatalog, ParallelOpposedRectanglesC11) {
  worst = 0.0;
  // 1 x b rectangles, separated by 0.01..100 times their shorter and their longer side.
  for (double b : kScales)
    for (double size : {std::min(1.0, b), std::max(1.0, b)})
      for (double sep : kScales) {
        const double c = sep * size;
        const double exact = test::parallelRectangles(1, b, c);
        const auto [f01, f10] = analyticPair(floorRect(1, b), ceilingRect(1, b, c));
        const std::string what = "1 x " + std::to_string(b) + " at " + std::to_string(c);
        expectRelative(f01, exact, what);
        expectRelative(f10, exact, what + " reverse");
      }
  std::printf("  worst relative error %.2e\n", worst);
}

TEST(FormFactorCatalog, ParallelOpposedRectanglesAcrossTheNearFarSwitch) {
  // The method switches from the contour integral to the point average at a
  // distance of a few element sizes: sweep across it finely, where the point
  // average is least accurate, for a square and a 0.01 strip.
  worst = 0.0;
  for (double b : {1.0, 0.01})
    for (double c = 0.5; c <= 5.0; c += 0.05) {
      const auto [f01, f10] = analyticPair(floorRect(1, b), ceilingRect(1, b, c));
      expectRelative(f01, test::parallelRectangles(1, b, c), "1 x " + std::to_string(b) + " at " + std::to_string(c));
    }
  std::printf("  worst relative error %.2e\n", worst);
}

TEST(FormFactorCatalog, PerpendicularRectanglesWithACommonEdgeC14) {
  worst = 0.0;
  // Common edge l = 1, floor width w and wall height h each 0.01..100.
  for (double w : kScales)
    for (double h : kScales) {
      const double exact = test::perpendicularRectangles(1, w, h);
      const auto [f01, f10] = analyticPair(floorRect(1, w), wall(0, 1, h));
      const std::string what = "w " + std::to_string(w) + " h " + std::to_string(h);
      expectRelative(f01, exact, what);
      expectRelative(f10, exact * w / h, what + " reverse");
    }
  std::printf("  worst relative error %.2e\n", worst);
}

TEST(FormFactorCatalog, CommonEdgeOfStrips) {
  // The case: a common edge 0.01 long between two 0.01 x 1 strips.
  const double exact = test::perpendicularRectangles(0.01, 1, 1);
  const auto [f01, f10] = analyticPair(floorRect(0.01, 1), wall(0, 0.01, 1));
  expectRelative(f01, exact, "0.01 common edge");
  expectRelative(f10, exact, "0.01 common edge reverse");
  // And two 0.01 x 1 strips along their long common edge.
  const double along = test::perpendicularRectangles(1, 0.01, 0.01);
  const auto [g01, g10] = analyticPair(floorRect(1, 0.01), wall(0, 1, 0.01));
  expectRelative(g01, along, "1 common edge, strips 0.01 wide");
  expectRelative(g10, along, "1 common edge, strips 0.01 wide, reverse");
}

TEST(FormFactorCatalog, AreaRatioOfAMillionAndARotatedFrame) {
  // A 1 x 0.001 strip along the foot of a 1 x 1000 wall; then the unit cube
  // corner pair turned about an oblique axis, off the axes and the origin.
  const double exact = test::perpendicularRectangles(1, 0.001, 1000);
  const auto [f01, f10] = analyticPair(floorRect(1, 0.001), wall(0, 1, 1000));
  expectRelative(f01, exact, "strip at a tall wall");
  expectRelative(f10, exact * 1e-6, "tall wall to strip");
  const glm::dmat3 turn(glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(DVec3(1, 2, 3))));
  const auto moved = [&](std::vector<DVec3> p) {
    for (DVec3& v : p) v = turn * v + DVec3(3.5, -2.25, 7.0);
    return p;
  };
  const auto [g01, g10] = analyticPair(moved(floorRect(1, 0.3)), moved(wall(-0.2, 0.7, 2)));
  const auto [h01, h10] = analyticPair(floorRect(1, 0.3), wall(-0.2, 0.7, 2));
  expectRelative(g01, h01, "turned pair");
  expectRelative(g10, h10, "turned pair reverse");
}

TEST(FormFactorCatalog, PerpendicularRectanglesSharingOnlyAVertex) {
  worst = 0.0;
  // The floor on x in [0, 1], the wall on x in [-1, 0]: they touch at the origin.
  for (double w : kScales)
    for (double h : kScales) {
      const double exact = test::perpendicularRectanglesAtCorner(1, w, h);
      const auto [f01, f10] = analyticPair(floorRect(1, w), wall(-1, 1, h));
      const std::string what = "corner w " + std::to_string(w) + " h " + std::to_string(h);
      expectRelative(f01, exact, what);
      expectRelative(f10, exact * w / h, what + " reverse");
    }
  std::printf("  worst relative error %.2e\n", worst);
}

TEST(FormFactorCatalog, CoaxialDiskPolygonsC41) {
  worst = 0.0;
  // Unit-area-equivalent 32-gons of radius 1 and radius r2, coaxial and
  // aligned, 0.01..100 radii apart. The reference integrates the same
  // polygons by brute force; the disks' closed form is printed beside it
  // (the polygons' factor differs from the disks' by up to a few 1e-4).
  for (double r2 : {0.1, 1.0, 10.0})
    for (double h : kScales) {
      const std::vector<DVec3> lower = test::diskPolygon(1, 0, 32, true);
      const std::vector<DVec3> upper = test::diskPolygon(r2, h, 32, false);
      const double reference = test::bruteForceFormFactor(lower, DVec3(0, 0, 1), upper, 1e-8);
      const auto [f01, f10] = analyticPair(lower, upper);
      std::printf("  r2 %5.2f h %6.2f: brute force %.8f, disks %.8f, analytic %.8f\n", r2, h, reference,
                  test::coaxialDisks(1, r2, h), f01);
      const std::string what = "disks r2 " + std::to_string(r2) + " h " + std::to_string(h);
      expectRelative(f01, reference, what);
      expectRelative(f10, reference / (r2 * r2), what + " reverse");
    }
  std::printf("  worst relative error %.2e\n", worst);
}

TEST(FormFactorCatalog, BruteForceReferenceMatchesTheClosedForms) {
  // The disks' reference is only as good as the brute force: check it where
  // the catalog has the answer, at the separations where it is hardest.
  for (double c : {0.01, 1.0, 100.0}) {
    const double got = test::bruteForceFormFactor(floorRect(1, 1), DVec3(0, 0, 1), ceilingRect(1, 1, c), 1e-8);
    EXPECT_NEAR(got / test::parallelRectangles(1, 1, c), 1.0, 1e-6) << "c " << c;
  }
  const double got = test::bruteForceFormFactor(floorRect(1, 0.01), DVec3(0, 0, 1), wall(0, 1, 0.01), 1e-8);
  EXPECT_NEAR(got / test::perpendicularRectangles(1, 0.01, 0.01), 1.0, 1e-6);
}

TEST(FormFactorCatalog, CubeFaces) {
  const auto [opposite, ignored] = analyticPair(floorRect(1, 1), ceilingRect(1, 1, 1));
  const auto [adjacent, ignored2] = analyticPair(floorRect(1, 1), wall(0, 1, 1));
  expectRelative(opposite, test::parallelRectangles(1, 1, 1), "cube, opposite faces");
  expectRelative(adjacent, test::perpendicularRectangles(1, 1, 1), "cube, adjacent faces");
}

/// A screen: the half-plane z = h, x < edge, between a floor and a ceiling.
class Screen final : public Visibility {
 public:
  Screen(double h, double edge) : h_(h), edge_(edge) {}
  bool visible(const DVec3& a, const DVec3&, const DVec3& b, const DVec3&) const override {
    if ((a.z - h_) * (b.z - h_) >= 0.0) return true;
    const double t = (h_ - a.z) / (b.z - a.z);
    return a.x + t * (b.x - a.x) >= edge_;
  }

 private:
  double h_, edge_;
};

TEST(FormFactorCatalog, OccludedPairFallsBackToTheVisibleShare) {
  // Unit squares 1 apart with a screen halfway covering x < 0.5: from a floor
  // point x the ceiling is seen where y_x >= 1 - x_x, a rectangle, so the
  // reference is a brute-force integral over the floor. The fallback's error
  // is what radiosity/NOTES.md states for occluded pairs.
  const Screen screen(0.5, 0.5);
  RadiosityMesh mesh;
  addPolygonPatch(mesh, floorRect(1, 1), 0, 0, MeshingLimits{});
  addPolygonPatch(mesh, ceilingRect(1, 1, 1), 0, 1, MeshingLimits{});
  FormFactorOptions options;
  options.visibility = &screen;
  Result<std::unique_ptr<FormFactorMethod>> method = makeFormFactorMethod(FormFactorKind::Analytic, mesh, options);
  ASSERT_TRUE(method.ok());
  FormFactorCounters counters;
  const FormFactorMatrix f = computeFormFactorMatrix(*method.value(), mesh.size(), counters);
  EXPECT_EQ(counters.pairsWeighted, 2u);  // once for each row
  const double reference = test::bruteForceVisibleFormFactor(
      floorRect(1, 1), DVec3(0, 0, 1),
      [](const DVec3& x) {
        const double x0 = std::max(0.0, 1.0 - x.x);
        return std::vector<DVec3>{{x0, 0, 1}, {x0, 1, 1}, {1, 1, 1}, {1, 0, 1}};
      },
      1e-7);
  const double error = std::abs(f(0, 1) - reference) / reference;
  std::printf("  screened squares: reference %.6f, analytic %.6f, relative error %.2e\n", reference, f(0, 1), error);
  // 3 x 3 Gauss points sample a share that steps across the screen's shadow.
  EXPECT_LT(error, 0.07);
  EXPECT_NEAR(f(1, 0), f(0, 1), 1e-7);
}

FormFactorMatrix cubeFormFactors(const RadiosityMesh& mesh) {
  Result<std::unique_ptr<FormFactorMethod>> method = makeFormFactorMethod(FormFactorKind::Analytic, mesh, {});
  EXPECT_TRUE(method.ok());
  FormFactorCounters counters;
  return computeFormFactorMatrix(*method.value(), mesh.size(), counters);
}

TEST(FormFactorCatalog, ClosedCubeRowsSumToOneAndAreReciprocal) {
  // One element per face, then 4 x 4 and 7 x 7 per face (elements sharing
  // edges and vertices across the cube's edges and corners).
  for (int k : {1, 4, 7}) {
    const RadiosityMesh mesh = test::closedCube(k);
    const FormFactorMatrix f = cubeFormFactors(mesh);
    double worstSum = 0.0, worstReciprocity = 0.0;
    for (std::size_t i = 0; i < mesh.size(); ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < mesh.size(); ++j) {
        sum += f(i, j);
        const double aij = mesh.elements[i].area * f(i, j), aji = mesh.elements[j].area * f(j, i);
        if (aij > 0.0) worstReciprocity = std::max(worstReciprocity, std::abs(aij - aji) / aij);
      }
      worstSum = std::max(worstSum, std::abs(sum - 1.0));
      // Tighter than the goal: exact factors leave only float storage's
      // rounding (the Gauss point average missed by 2e-5 at the creases).
      EXPECT_NEAR(sum, 1.0, 1e-6) << k << " x " << k << " per face, row " << i;
    }
    std::printf("  %d x %d per face: worst |row sum - 1| %.2e, reciprocity %.2e\n", k, k, worstSum, worstReciprocity);
    EXPECT_LT(worstReciprocity, 1e-6);
  }
}

TEST(FormFactorCatalog, ClosedFurnaceWithAnalyticFactors) {
  // B = E / (1 - rho) on every element of the closed cube, for rho up to 0.999.
  const RadiosityMesh mesh = test::closedCube(4);
  const FormFactorMatrix f = cubeFormFactors(mesh);
  for (double rho : {0.5, 0.9, 0.99, 0.999}) {
    const RadiositySystem system = test::uniformSystem(mesh, rho, 1.0);
    SolveOptions options;
    options.tolerance = 1e-9;
    options.maxIterations = 100000;
    Result<Solution> s = solveJacobi(system, f, options);
    ASSERT_TRUE(s.ok()) << s.error().message;
    const double exact = 1.0 / (1.0 - rho);
    double worstB = 0.0;
    for (const DVec3& b : s->radiosity) worstB = std::max(worstB, std::abs(b.x / exact - 1.0));
    std::printf("  rho %.3f: worst relative error of B %.2e\n", rho, worstB);
    EXPECT_LT(worstB, 1e-3) << "rho " << rho;
  }
}

}  // namespace
}  // namespace penumbra
