// The solvers at the numerical extremes, against closed forms: the furnace
// B = E / (1 - rho), Jacobi's iteration count, rho = 1, no emitter, patches of
// area ratio 1e6 and patches almost touching.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/setting_names.h"
#include "radiosity/form_factors.h"
#include "radiosity/solver.h"
#include "test_meshes.h"
#include "view_factors.h"

namespace penumbra {
namespace {

FormFactorMatrix formFactors(const RadiosityMesh& mesh, FormFactorKind method, int resolution = 64) {
  FormFactorOptions options;
  options.hemicubeResolution = resolution;
  Result<std::unique_ptr<FormFactorMethod>> m = makeFormFactorMethod(method, mesh, options);
  EXPECT_TRUE(m.ok());
  FormFactorCounters counters;
  return computeFormFactorMatrix(*m.value(), mesh.size(), counters);
}

/// The furnace's F: the hemicube's rows of a closed enclosure sum to 1 up to
/// float rounding, which is what B = E / (1 - rho) needs at rho = 0.999.
const FormFactorMatrix& furnaceFormFactors(const RadiosityMesh& mesh) {
  static const FormFactorMatrix f = formFactors(mesh, FormFactorKind::Hemicube);
  return f;
}

const RadiosityMesh& furnaceMesh() {
  static const RadiosityMesh mesh = test::closedCube(2);
  return mesh;
}

/// The first k at which Jacobi's relative residual, rho^(k+1) (1 - rho) /
/// (1 - rho^(k+1)) in a furnace started from B_0 = E, is below tol.
int exactJacobiIterations(double rho, double tol) {
  if (rho == 0.0) return 0;
  for (int k = 0;; ++k) {
    const double p = std::pow(rho, k + 1);
    if (p * (1 - rho) / (1 - p) < tol) return k;
  }
}

TEST(Solver, FurnaceRowSumsAreOne) {
  const FormFactorMatrix& f = furnaceFormFactors(furnaceMesh());
  for (std::size_t i = 0; i < f.size(); ++i) {
    double sum = 0.0;
    for (float x : f.row(i)) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-6) << "row " << i;
  }
}

TEST(Solver, JacobiFurnace) {
  const RadiosityMesh& mesh = furnaceMesh();
  const double tol = 1e-8;
  for (double rho : {0.0, 0.5, 0.9, 0.99, 0.999}) {
    const RadiositySystem system = test::uniformSystem(mesh, rho, 1.0);
    SolveOptions options;
    options.tolerance = tol;
    options.maxIterations = 100000;
    Result<Solution> s = solveJacobi(system, furnaceFormFactors(mesh), options);
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_TRUE(s->converged);
    const double exact = 1.0 / (1.0 - rho);
    // A residual of tol leaves an error of up to tol / (1 - rho); float F adds ~1e-7 / (1 - rho).
    const double allowed = (tol + 2e-7) / (1.0 - rho);
    for (const DVec3& b : s->radiosity) EXPECT_NEAR(b.x / exact, 1.0, allowed) << "rho " << rho;
    const int expected = exactJacobiIterations(rho, tol);
    const double textbook = rho == 0.0 ? 0.0 : std::log(tol) / std::log(rho);
    std::printf("  rho %.3f: %d iterations, exact prediction %d, log(tol)/log(rho) = %.1f\n", rho, s->iterations,
                expected, textbook);
    EXPECT_NEAR(s->iterations, expected, 1) << "rho " << rho;
    // The relative residual carries a factor (1 - rho), so the count is
    // log(tol / (1 - rho)) / log(rho): at most the textbook figure.
    EXPECT_LE(s->iterations, textbook + 1);
  }
}

TEST(Solver, GaussSeidelAndSouthwellFurnace) {
  const RadiosityMesh& mesh = furnaceMesh();
  for (double rho : {0.5, 0.9, 0.99, 0.999}) {
    const RadiositySystem system = test::uniformSystem(mesh, rho, 1.0);
    SolveOptions options;
    options.tolerance = 1e-8;
    options.maxIterations = 100000;
    Result<Solution> jacobi = solveJacobi(system, furnaceFormFactors(mesh), options);
    Result<Solution> gs = solveGaussSeidel(system, furnaceFormFactors(mesh), options);
    DenseColumns columns(furnaceFormFactors(mesh));
    Result<Solution> sw = solveSouthwell(system, columns, options);
    ASSERT_TRUE(gs.ok() && sw.ok() && jacobi.ok());
    const double exact = 1.0 / (1.0 - rho);
    const double allowed = (1e-8 + 2e-7) / (1.0 - rho);
    for (std::size_t i = 0; i < mesh.size(); ++i) {
      EXPECT_NEAR(gs->radiosity[i].y / exact, 1.0, allowed) << "gauss-seidel rho " << rho;
      EXPECT_NEAR(sw->radiosity[i].z / exact, 1.0, allowed) << "southwell rho " << rho;
    }
    EXPECT_LE(gs->iterations, jacobi->iterations) << "rho " << rho;
    std::printf("  rho %.3f: jacobi %d, gauss-seidel %d, southwell %d iterations\n", rho, jacobi->iterations,
                gs->iterations, sw->iterations);
  }
}

TEST(Solver, ReflectanceOneInClosedSceneIsRefused) {
  const RadiosityMesh& mesh = furnaceMesh();
  const RadiositySystem system = test::uniformSystem(mesh, 1.0, 1.0);
  SolveOptions options;
  Result<Solution> jacobi = solveJacobi(system, furnaceFormFactors(mesh), options);
  ASSERT_FALSE(jacobi.ok());
  EXPECT_NE(jacobi.error().message.find("no steady state"), std::string::npos) << jacobi.error().message;
  EXPECT_NE(jacobi.error().message.find("lower the reflectance"), std::string::npos);
  EXPECT_FALSE(solveGaussSeidel(system, furnaceFormFactors(mesh), options).ok());
  DenseColumns columns(furnaceFormFactors(mesh));
  EXPECT_FALSE(solveSouthwell(system, columns, options).ok());
}

TEST(Solver, NoEmitterGivesZero) {
  const RadiosityMesh& mesh = furnaceMesh();
  const RadiositySystem system = test::uniformSystem(mesh, 0.8, 0.0);
  Result<Solution> s = solveJacobi(system, furnaceFormFactors(mesh), SolveOptions{});
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->converged);
  EXPECT_EQ(s->iterations, 0);
  for (const DVec3& b : s->radiosity) EXPECT_EQ(b, DVec3(0.0));
  DenseColumns columns(furnaceFormFactors(mesh));
  Result<Solution> sw = solveSouthwell(system, columns, SolveOptions{});
  ASSERT_TRUE(sw.ok());
  for (const DVec3& b : sw->radiosity) EXPECT_EQ(b, DVec3(0.0));
}

TEST(Solver, IterationLimitWarns) {
  const RadiosityMesh& mesh = furnaceMesh();
  const RadiositySystem system = test::uniformSystem(mesh, 0.9, 1.0);
  SolveOptions options;
  options.tolerance = 1e-12;
  options.maxIterations = 3;
  int reported = 0;
  options.onIteration = [&](const IterationReport& r) { EXPECT_EQ(r.iteration, reported++); };
  Result<Solution> s = solveJacobi(system, furnaceFormFactors(mesh), options);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->converged);
  EXPECT_EQ(s->iterations, 3);
  EXPECT_EQ(reported, 4);  // iterations 0 (the start, B = E) to 3
  EXPECT_NE(s->warning.find("iteration limit"), std::string::npos);
  // Residual of B_k in the furnace: rho^(k+1) (1 - rho) / (1 - rho^(k+1)).
  EXPECT_NEAR(s->reports[2].residual, std::pow(0.9, 3) * 0.1 / (1 - std::pow(0.9, 3)), 1e-6);
}

TEST(Solver, CancellationReturnsTheIterateOfTheIterationReached) {
  const RadiosityMesh& mesh = furnaceMesh();
  const RadiositySystem system = test::uniformSystem(mesh, 0.9, 1.0);
  for (const char* solver : {"jacobi", "gauss-seidel", "southwell"}) {
    CancelToken token;
    SolveOptions options;
    options.tolerance = 1e-12;
    options.cancel = &token;
    // Asked to stop while iteration 2 is reported: the solve ends there, with that iterate.
    options.onIteration = [&](const IterationReport& r) {
      if (r.iteration == 2) token.request();
    };
    DenseColumns columns(furnaceFormFactors(mesh));
    Result<Solution> s = std::string(solver) == "jacobi"         ? solveJacobi(system, furnaceFormFactors(mesh), options)
                         : std::string(solver) == "gauss-seidel" ? solveGaussSeidel(system, furnaceFormFactors(mesh), options)
                                                                 : solveSouthwell(system, columns, options);
    ASSERT_TRUE(s.ok()) << solver;
    EXPECT_TRUE(s->cancelled) << solver;
    EXPECT_FALSE(s->converged) << solver;
    EXPECT_EQ(s->iterations, 2) << solver;
    EXPECT_NE(s->warning.find("interrupted"), std::string::npos) << solver;
    EXPECT_DOUBLE_EQ(relativeResidual(system, furnaceFormFactors(mesh), s->radiosity), s->residual) << solver;
  }
}

/// A 1 x 1 emitter and a 1e-3 x 1e-3 receiver 0.5 above its centre, facing it:
/// area ratio 1e6. The receiver sees the emitter with F = 4 F_corner(0.5, 0.5, 0.5).
TEST(Solver, AreaRatioOneMillion) {
  for (FormFactorKind method : {FormFactorKind::Analytic, FormFactorKind::Hemicube}) {
    RadiosityMesh mesh;
    const double s = 1e-3;
    addPolygonPatch(mesh, {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}}, 0, 0, {});
    addPolygonPatch(mesh, {{-s / 2, -s / 2, 0.5}, {-s / 2, s / 2, 0.5}, {s / 2, s / 2, 0.5}, {s / 2, -s / 2, 0.5}}, 0, 1,
                    {});
    RadiositySystem system = test::uniformSystem(mesh, 0.5, 0.0);
    system.emission[0] = DVec3(1.0);
    const FormFactorMatrix f = formFactors(mesh, method, 256);
    const FormFactorChecks checks = checkFormFactors(f, system.area);
    EXPECT_EQ(checks.negative + checks.notFinite, 0u);
    const double exact = 4 * test::pointToCornerRectangle(0.5, 0.5, 0.5);
    EXPECT_NEAR(f(1, 0), exact, exact * (method == FormFactorKind::Analytic ? 1e-5 : 1e-2)) << settingName(method);
    SolveOptions options;
    options.tolerance = 1e-10;
    Result<Solution> solved = solveJacobi(system, f, options);
    ASSERT_TRUE(solved.ok());
    // The emitter gets back at most rho * A_small / A_big of what it sends: 1 + O(1e-6).
    EXPECT_NEAR(solved->radiosity[0].x, 1.0, 1e-6) << settingName(method);
    EXPECT_NEAR(solved->radiosity[1].x, 0.5 * f(1, 0) * solved->radiosity[0].x, 1e-9) << settingName(method);
  }
}

/// Two unit squares 1e-4 apart: F is within 2e-4 of 1 and must not exceed it;
/// B_0 = E / (1 - rho^2 F^2) and B_1 = rho F B_0. The analytic integrand
/// falls from 1 to 1/2 in a band of width ~c along the edges, which 3 x 3
/// Gauss points do not resolve: it reaches 2e-4, the hemicube 1e-3.
TEST(Solver, PatchesAlmostTouching) {
  for (FormFactorKind method : {FormFactorKind::Analytic, FormFactorKind::Hemicube}) {
    RadiosityMesh mesh;
    const double c = 1e-4;
    addPolygonPatch(mesh, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, 0, 0, {});
    addPolygonPatch(mesh, {{0, 0, c}, {0, 1, c}, {1, 1, c}, {1, 0, c}}, 0, 1, {});
    RadiositySystem system = test::uniformSystem(mesh, 0.5, 0.0);
    system.emission[0] = DVec3(1.0);
    const FormFactorMatrix f = formFactors(mesh, method, 256);
    const double exact = test::parallelRectangles(1, 1, c);
    EXPECT_NEAR(f(0, 1), exact, method == FormFactorKind::Analytic ? 3e-4 : 2e-3) << settingName(method);
    EXPECT_LE(f(0, 1), 1.0 + 1e-7);
    SolveOptions options;
    options.tolerance = 1e-10;
    Result<Solution> solved = solveGaussSeidel(system, f, options);
    ASSERT_TRUE(solved.ok());
    const double fd = f(0, 1), rho = 0.5;
    EXPECT_NEAR(solved->radiosity[0].x, 1.0 / (1 - rho * rho * fd * fd), 1e-8) << settingName(method);
    EXPECT_NEAR(solved->radiosity[1].x, rho * fd / (1 - rho * rho * fd * fd), 1e-8) << settingName(method);
  }
}

/// Progressive refinement with rows computed on demand (O(n) memory) agrees
/// with the dense solvers on a reciprocal F.
TEST(Solver, SouthwellOnDemandMatchesDense) {
  const RadiosityMesh mesh = test::closedCube(3);
  RadiositySystem system = test::uniformSystem(mesh, 0.7, 0.0);
  system.emission[0] = DVec3(1.0, 2.0, 3.0);
  system.reflectance[5] = DVec3(0.1, 0.5, 0.9);
  FormFactorOptions options;
  std::unique_ptr<FormFactorMethod> analytic = makeAnalyticFormFactors(mesh, options);
  FormFactorCounters counters;
  const FormFactorMatrix f = computeFormFactorMatrix(*analytic, mesh.size(), counters);
  SolveOptions solve;
  solve.tolerance = 1e-7;
  Result<Solution> dense = solveJacobi(system, f, solve);
  OnDemandColumns columns(*analytic, system.area);
  Result<Solution> onDemand = solveSouthwell(system, columns, solve);
  ASSERT_TRUE(dense.ok() && onDemand.ok());
  EXPECT_TRUE(onDemand->residualIsBound);
  EXPECT_TRUE(onDemand->converged);
  EXPECT_GT(columns.rowsComputed(), 0u);
  // The two differ by the solve tolerances and by F's reciprocity error.
  for (std::size_t i = 0; i < mesh.size(); ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(onDemand->radiosity[i][c], dense->radiosity[i][c], 1e-4 * (1 + dense->radiosity[i][c])) << i;
  // The bound it stopped on really bounds the residual of the system it
  // solves: the one of the reciprocal F, F'_ji = A_i F_ij / A_j.
  FormFactorMatrix reciprocal(mesh.size());
  for (std::size_t i = 0; i < mesh.size(); ++i)
    for (std::size_t j = 0; j < mesh.size(); ++j) reciprocal(j, i) = float(system.area[i] * f(i, j) / system.area[j]);
  EXPECT_LT(relativeResidual(system, reciprocal, onDemand->radiosity), solve.tolerance);
}

}  // namespace
}  // namespace penumbra
