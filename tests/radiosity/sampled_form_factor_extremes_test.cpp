// The sampled form-factor methods (raycast, hemicube) at the extremes of the
// catalog: two single-element patches (no subdivision hiding the error) from
// Howell's families at separations 0.01 to 100 times their size, the closed
// box's row sums, and the closed furnace up to rho = 0.999. The tolerances
// are what each method reaches (radiosity/NOTES.md, the accuracy table), so a
// regression fails; where a method cannot reach 1 % the bound asserted is its
// real one (NOTES.md's Limits say why).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/setting_names.h"
#include "radiosity/form_factors.h"
#include "radiosity/hemicube_subdivision.h"
#include "radiosity/mesher.h"
#include "radiosity/pipeline.h"
#include "radiosity/solver.h"
#include "test_meshes.h"
#include "view_factors.h"

namespace penumbra {
namespace {

std::vector<DVec3> floorSquare() { return {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}; }
std::vector<DVec3> ceilingSquare(double c) { return {{0, 0, c}, {0, 1, c}, {1, 1, c}, {1, 0, c}}; }
std::vector<DVec3> wall(double h) { return {{0, 0, 0}, {0, 0, h}, {1, 0, h}, {1, 0, 0}}; }

/// F from patch 0 to patch 1 and back, each patch one element unless `edge` > 0.
std::pair<double, double> twoPatches(FormFactorKind kind, const std::vector<DVec3>& a, const std::vector<DVec3>& b,
                                     const FormFactorOptions& options = {}, double edge = 0.0) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = edge;
  addPolygonPatch(mesh, a, 0, 0, limits);
  addPolygonPatch(mesh, b, 0, 1, limits);
  Result<std::unique_ptr<FormFactorMethod>> method = makeFormFactorMethod(kind, mesh, options);
  EXPECT_TRUE(method.ok());
  FormFactorCounters counters;
  const FormFactorMatrix f = computeFormFactorMatrix(*method.value(), mesh.size(), counters);
  return {patchFormFactor(mesh, f, 0, 1), patchFormFactor(mesh, f, 1, 0)};
}

double relative(double got, double exact) { return std::abs(got - exact) / exact; }

void expectWithin(double got, double exact, double tolerance, const std::string& what) {
  std::printf("  %-44s exact %.6g got %.6g rel. error %.2e (tol %.0e)\n", what.c_str(), exact, got,
              relative(got, exact), tolerance);
  EXPECT_LT(relative(got, exact), tolerance) << what << ": exact " << exact << ", got " << got;
}

const double kSeparations[] = {0.01, 0.1, 1.0, 10.0, 100.0};

// ---- raycast at its default settings (16 sample pairs), one element each ----

// The unoccluded value is the point-to-polygon kernel at Gauss points of the
// receiver, on cells refined towards the other's outline when it is near
// (radiosity/raycast_samples.h): 1e-4 or better at every separation.
double raycastParallelTolerance(double c) { return c < 0.05 ? 1e-4 : 2e-5; }

TEST(RaycastExtremes, ParallelSquares) {
  for (double c : kSeparations) {
    const double exact = test::parallelRectangles(1, 1, c);
    const auto [f01, f10] = twoPatches(FormFactorKind::Raycast, floorSquare(), ceilingSquare(c));
    expectWithin(f01, exact, raycastParallelTolerance(c), "raycast parallel c=" + std::to_string(c));
    expectWithin(f10, exact, raycastParallelTolerance(c), "raycast parallel reverse");
  }
}

// The common edge, aspect ratios 0.01 to 100: the kernel's gradient is
// log-singular along it. Where the wall is a strip 0.01 high, the floor's
// factor to it (0.0049) lives within about 0.01 of the edge, finer than the
// cell budget (kMaxCells) resolves along an edge 100 times longer: 6 % there.
TEST(RaycastExtremes, PerpendicularWithCommonEdge) {
  const double forward[] = {7e-2, 2e-3, 1e-4, 1e-4, 1e-4}, reverse[] = {7e-3, 2e-3, 1e-4, 1e-4, 1e-4};
  for (int k = 0; k < 5; ++k) {
    const double h = kSeparations[k];
    const double exact = test::perpendicularRectangles(1, 1, h);
    const auto [f01, f10] = twoPatches(FormFactorKind::Raycast, floorSquare(), wall(h));
    expectWithin(f01, exact, forward[k], "raycast perpendicular h=" + std::to_string(h));
    expectWithin(f10, exact / h, reverse[k], "raycast perpendicular reverse");
  }
}

TEST(RaycastExtremes, CoaxialDisks) {
  for (double h : kSeparations) {
    const double exact = test::coaxialDisks(1, 1, h);
    const auto [f01, f10] =
        twoPatches(FormFactorKind::Raycast, test::diskPolygon(1, 0, 48, true), test::diskPolygon(1, h, 48, false));
    const double tolerance = h < 0.05 ? 3e-3 : 3e-5;
    expectWithin(f01, exact, tolerance, "raycast disks h=" + std::to_string(h));
    expectWithin(f10, exact, tolerance, "raycast disks reverse");
  }
}

// The numbers on main: adjacent 0.301 (+50 %), squares 0.01 apart 0.045 (-95 %).
TEST(RaycastExtremes, CubeFaces) {
  const auto [opposite, o2] = twoPatches(FormFactorKind::Raycast, floorSquare(), ceilingSquare(1));
  const auto [adjacent, a2] = twoPatches(FormFactorKind::Raycast, floorSquare(), wall(1));
  expectWithin(opposite, test::parallelRectangles(1, 1, 1), 2e-5, "raycast cube opposite");
  expectWithin(adjacent, test::perpendicularRectangles(1, 1, 1), 1e-4, "raycast cube adjacent");
}

// ---- hemicube at 256 pixels, one element each: the point estimate at the centroid ----

// Its error is the centroid's F against the area's (20 % at c = 1, falling as
// (size / c)^2) and, far away, the pixels: at c = 100 the square covers about
// two pixels of the top face.
TEST(HemicubeExtremes, ParallelSquaresAreThePointEstimate) {
  const double bound[] = {2.5e-2, 0.2, 0.22, 0.15, 1.6};
  for (int k = 0; k < 5; ++k) {
    const double c = kSeparations[k];
    const double exact = test::parallelRectangles(1, 1, c);
    const auto [f01, f10] = twoPatches(FormFactorKind::Hemicube, floorSquare(), ceilingSquare(c));
    expectWithin(f01, exact, bound[k], "hemicube parallel c=" + std::to_string(c));
  }
}

// ---- hemicube with the subdivision criterion on ----

/// F from patch 0 to patch 1 and back, with both patches split by the
/// hemicube's criterion at `threshold`; also the elements it made.
struct Subdivided {
  double f01, f10;
  std::size_t elements;
};
Subdivided hemicubeSubdivided(const std::vector<DVec3>& a, const std::vector<DVec3>& b, double threshold,
                              int resolution = 256) {
  RadiosityMesh mesh;
  addPolygonPatch(mesh, a, 0, 0, MeshingLimits{});
  addPolygonPatch(mesh, b, 0, 1, MeshingLimits{});
  subdivideForHemicube(mesh, threshold, 20000);
  FormFactorOptions options;
  options.hemicubeResolution = resolution;
  Result<std::unique_ptr<FormFactorMethod>> method = makeFormFactorMethod(FormFactorKind::Hemicube, mesh, options);
  EXPECT_TRUE(method.ok());
  FormFactorCounters counters;
  const FormFactorMatrix f = computeFormFactorMatrix(*method.value(), mesh.size(), counters);
  return {patchFormFactor(mesh, f, 0, 1), patchFormFactor(mesh, f, 1, 0), mesh.size()};
}

// At threshold 0.25 (the value docs/cli.md suggests). What the criterion
// cannot cure it cannot: far small patches alias (c >= 10: the square covers
// 13 and 1.3 pixels of the top face; a finer resolution is the cure), and a
// 0.01-high strip seen from the floor beside it (F = 0.0049) is missed by
// the point estimate at every element the budget allows, since its bounding
// sphere, not its height, sets the criterion's distance.
TEST(HemicubeExtremes, SubdividedCatalog) {
  const double parallelBound[] = {2e-2, 2e-2, 4e-3, 0.13, 1.6};
  for (int k = 0; k < 5; ++k) {
    const double c = kSeparations[k];
    const Subdivided s = hemicubeSubdivided(floorSquare(), ceilingSquare(c), 0.25);
    const double exact = test::parallelRectangles(1, 1, c);
    expectWithin(s.f01, exact, parallelBound[k], "hemicube subdivided parallel c=" + std::to_string(c));
    expectWithin(s.f10, exact, parallelBound[k], "  (" + std::to_string(s.elements) + " elements) reverse");
  }
  const double forward[] = {0.7, 2e-2, 1e-3, 1e-4}, reverse[] = {1e-2, 1.2e-2, 1e-3, 8e-3};
  for (int k = 0; k < 4; ++k) {
    const double h = kSeparations[k];
    const Subdivided s = hemicubeSubdivided(floorSquare(), wall(h), 0.25);
    const double exact = test::perpendicularRectangles(1, 1, h);
    expectWithin(s.f01, exact, forward[k], "hemicube subdivided perpendicular h=" + std::to_string(h));
    expectWithin(s.f10, exact / h, reverse[k], "  (" + std::to_string(s.elements) + " elements) reverse");
  }
  for (double h : {10.0, 100.0}) {
    const Subdivided s =
        hemicubeSubdivided(test::diskPolygon(1, 0, 48, true), test::diskPolygon(1, h, 48, false), 0.25);
    expectWithin(s.f01, test::coaxialDisks(1, 1, h), h < 50 ? 6e-3 : 5e-2,
                 "hemicube subdivided disks h=" + std::to_string(h));
  }
}

// ---- the closed box: row sums, and the furnace B = E / (1 - rho) ----

/// The unit cube's six walls facing inwards, every one emitting L_e = 1 and
/// reflecting rho, split into elements of edge 1/4 (96 elements).
Scene closedFurnace(double rho) {
  Scene scene;
  Material glow;
  glow.diffuse = Rgb(float(rho));
  glow.emission = Rgb(1.0f);
  const MaterialId id = scene.addMaterial("glow", glow);
  const RadiosityMesh cube = test::closedCube(1);
  for (const Element& e : cube.elements)
    scene.polygons.push_back({{Vec3(cube.corner(e, 0)), Vec3(cube.corner(e, 1)), Vec3(cube.corner(e, 2)),
                               Vec3(cube.corner(e, 3))},
                              id, "wall"});
  scene.radiosity.maxElementEdge = 0.25;
  return scene;
}

Result<RadiosityResult> solveFurnace(double rho, FormFactorKind method, double hemicubeSubdivide = 0.0) {
  RadiosityOptions o;
  o.settings = closedFurnace(rho).radiosity;
  o.settings.formFactors = method;
  o.settings.hemicubeSubdivide = hemicubeSubdivide;
  o.settings.solver = SolverKind::GaussSeidel;
  o.settings.tolerance = 1e-10;
  o.settings.maxIterations = 200000;
  Diagnostics diagnostics;
  return solveRadiosity(closedFurnace(rho), o, diagnostics);
}

/// The largest |B_i / B_exact - 1| of a furnace solution.
double furnaceError(const RadiosityResult& r, double rho) {
  const double exact = kPi / (1.0 - rho);
  double largest = 0.0;
  for (const DVec3& b : r.solution.radiosity) largest = std::max(largest, std::abs(b.x / exact - 1.0));
  return largest;
}

// On main raycast's rows summed to 1.0x here (the disk term at the cube's
// edges), B was 12 % off at rho = 0.5 and rho >= 0.9 was refused.
TEST(RaycastExtremes, ClosedBoxRowsAndFurnace) {
  for (double rho : {0.5, 0.9, 0.99, 0.999}) {
    Result<RadiosityResult> r = solveFurnace(rho, FormFactorKind::Raycast);
    ASSERT_TRUE(r.ok()) << "rho " << rho << ": " << r.error().message;
    ASSERT_EQ(r->mesh.size(), 96u);
    const double error = furnaceError(r.value(), rho);
    std::printf("  raycast furnace rho=%.3f: rows %.7f..%.7f, largest |B/B_exact - 1| %.2e\n", rho,
                r->checks->minRowSum, r->checks->maxRowSum, error);
    EXPECT_LE(r->checks->maxRowSum, 1.0 + 1e-3);
    EXPECT_LT(error, 1e-3) << "rho " << rho;
  }
}

// The hemicube's rows of a closed box sum to 1 by its normalised table; the
// subdivision criterion must not break that.
TEST(HemicubeExtremes, ClosedFurnaceWithSubdivision) {
  for (double rho : {0.5, 0.9, 0.99, 0.999}) {
    Result<RadiosityResult> r = solveFurnace(rho, FormFactorKind::Hemicube, 0.25);
    ASSERT_TRUE(r.ok()) << "rho " << rho << ": " << r.error().message;
    const double error = furnaceError(r.value(), rho);
    std::printf("  hemicube furnace rho=%.3f (%zu elements): rows %.7f..%.7f, largest |B/B_exact - 1| %.2e\n", rho,
                r->mesh.size(), r->checks->minRowSum, r->checks->maxRowSum, error);
    EXPECT_LT(error, 1e-3) << "rho " << rho;
    // What --stats says of the hemicube's error on this mesh (docs/outputs.md).
    const Stats& stats = r->stats;
    EXPECT_EQ(stats.number("form_factors.hemicube_resolution"), 256.0);
    EXPECT_EQ(stats.number("form_factors.hemicube_subdivide"), 0.25);
    EXPECT_LE(stats.number("form_factors.hemicube_max_unreliability"), 0.25);
    // The midpoint rule over the faces misses the delta integral by O(1/R^2).
    EXPECT_GT(stats.number("form_factors.hemicube_delta_error"), 0.0);
    EXPECT_LT(stats.number("form_factors.hemicube_delta_error"), 1e-4);
    const double asymmetry = stats.number("form_factors.hemicube_asymmetry");
    EXPECT_GT(asymmetry, 0.0);  // a point estimate is never exactly reciprocal
    EXPECT_LT(asymmetry, 0.05);
  }
}

// ---- the refusal names the element, its row sum and reflectance, and the fix ----

RadiositySystem threeElements(double rho) {
  RadiositySystem s;
  for (int k = 0; k < 3; ++k) {
    s.area.push_back(1.0);
    s.reflectance.push_back(DVec3(rho));
    s.emission.push_back(DVec3(1.0));
  }
  return s;
}

TEST(Refusal, RowSumAboveOneNamesTheElementAndTheFix) {
  // Element 2's row sums to 1.2: with rho = 0.9 it reflects 1.08 of what it receives.
  FormFactorMatrix f(3);
  f(0, 1) = f(0, 2) = 0.4f;
  f(1, 0) = f(1, 2) = 0.4f;
  f(2, 0) = f(2, 1) = 0.6f;
  Result<Solution> s = solveJacobi(threeElements(0.9), f, SolveOptions{});
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  std::printf("  %s\n", m.c_str());
  EXPECT_NE(m.find("element 2 "), std::string::npos) << m;
  EXPECT_NE(m.find("summing to 1.2"), std::string::npos) << m;
  EXPECT_NE(m.find("reflectance 0.9"), std::string::npos) << m;
  EXPECT_NE(m.find("1.08 times"), std::string::npos) << m;
  EXPECT_NE(m.find("finer mesh"), std::string::npos) << m;
  EXPECT_NE(m.find("analytic"), std::string::npos) << m;
  EXPECT_EQ(m.find("reflectance 1"), std::string::npos) << m;
}

TEST(Refusal, WithTheMeshItGivesThePatchAndCentroid) {
  RadiosityMesh mesh = test::closedCube(1);
  mesh.elements.resize(3);
  FormFactorMatrix f(3);
  f(0, 1) = f(0, 2) = 0.4f;
  f(1, 0) = f(1, 2) = 0.4f;
  f(2, 0) = f(2, 1) = 0.6f;
  const Status s = checkSolvable(threeElements(0.9), f, &mesh);
  ASSERT_FALSE(s.ok());
  const Element& e = mesh.elements[2];
  const std::string centroid = std::to_string(e.centroid.x).substr(0, 3);
  EXPECT_NE(s.message().find("element 2 (patch 2, centroid " + centroid), std::string::npos) << s.message();
}

TEST(Refusal, ReflectanceOneSaysSoOnlyWhenItIsOne) {
  FormFactorMatrix f(3);
  f(0, 1) = f(0, 2) = 0.5f;
  f(1, 0) = f(1, 2) = 0.5f;
  f(2, 0) = f(2, 1) = 0.5f;
  Result<Solution> s = solveJacobi(threeElements(1.0), f, SolveOptions{});
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  EXPECT_NE(m.find("reflectance 1,"), std::string::npos) << m;
  EXPECT_NE(m.find("row sum 1:"), std::string::npos) << m;
  EXPECT_NE(m.find("lower the reflectance"), std::string::npos) << m;
  SolveOptions long_;
  long_.maxIterations = 100000;
  EXPECT_TRUE(solveJacobi(threeElements(0.999), f, long_).ok());
}

}  // namespace
}  // namespace penumbra
