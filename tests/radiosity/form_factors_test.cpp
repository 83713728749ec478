// Every form-factor method against closed-form view factors at near, middle
// and far separations. The tolerances are what each method reaches at the
// stated setting (measured; see radiosity/NOTES.md for the table), so a
// regression in accuracy fails.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/setting_names.h"
#include "radiosity/form_factors.h"
#include "radiosity/mesher.h"
#include "view_factors.h"

namespace penumbra {
namespace {

struct Setting {
  FormFactorKind method;
  double elementEdge;  // max element edge length, in units of the patches' size
  FormFactorOptions options;
};

Setting analytic(double edge) {
  Setting s{FormFactorKind::Analytic, edge, {}};
  s.options.quadratureOrder = 3;
  return s;
}

Setting hemicube(double edge, int resolution) {
  Setting s{FormFactorKind::Hemicube, edge, {}};
  s.options.hemicubeResolution = resolution;
  return s;
}

Setting raycast(double edge, int samples) {
  Setting s{FormFactorKind::Raycast, edge, {}};
  s.options.raycastSamples = samples;
  return s;
}

/// F from patch 0 to patch 1 of a two-patch mesh, and from 1 to 0.
std::pair<double, double> twoPatchFormFactors(const std::vector<DVec3>& a, const std::vector<DVec3>& b,
                                              const Setting& setting) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = setting.elementEdge;
  addPolygonPatch(mesh, a, 0, 0, limits);
  addPolygonPatch(mesh, b, 0, 1, limits);
  Result<std::unique_ptr<FormFactorMethod>> method = makeFormFactorMethod(setting.method, mesh, setting.options);
  EXPECT_TRUE(method.ok());
  FormFactorCounters counters;
  const FormFactorMatrix f = computeFormFactorMatrix(*method.value(), mesh.size(), counters);
  return {patchFormFactor(mesh, f, 0, 1), patchFormFactor(mesh, f, 1, 0)};
}

void expectRelative(double measured, double exact, double tolerance, const std::string& what) {
  const double error = std::abs(measured - exact) / exact;
  std::printf("  %-48s exact %.6f got %.6f rel. error %.2e (tol %.0e)\n", what.c_str(), exact, measured, error,
              tolerance);
  EXPECT_LT(error, tolerance) << what << ": exact " << exact << ", got " << measured;
}

std::vector<DVec3> floorSquare(double a) { return {{0, 0, 0}, {a, 0, 0}, {a, a, 0}, {0, a, 0}}; }
std::vector<DVec3> ceilingSquare(double a, double c) { return {{0, 0, c}, {0, a, c}, {a, a, c}, {a, 0, c}}; }
std::vector<DVec3> wallRectangle(double l, double h) { return {{0, 0, 0}, {0, 0, h}, {l, 0, h}, {l, 0, 0}}; }

struct Case {
  Setting setting;
  double tolerance[3];  // near, middle, far
};

void parallelRectangles(const Case& c) {
  const double separations[3] = {0.2, 1.0, 5.0};
  for (int k = 0; k < 3; ++k) {
    const double exact = test::parallelRectangles(1, 1, separations[k]);
    const auto [f01, f10] = twoPatchFormFactors(floorSquare(1), ceilingSquare(1, separations[k]), c.setting);
    expectRelative(f01, exact, c.tolerance[k], std::string(settingName(c.setting.method)) + " parallel c=" + std::to_string(separations[k]));
    expectRelative(f10, exact, c.tolerance[k], std::string(settingName(c.setting.method)) + " parallel reverse");
  }
}

void perpendicularRectangles(const Case& c) {
  const double heights[3] = {0.2, 1.0, 5.0};
  for (int k = 0; k < 3; ++k) {
    const double exact = test::perpendicularRectangles(1, 1, heights[k]);
    const auto [f01, f10] = twoPatchFormFactors(floorSquare(1), wallRectangle(1, heights[k]), c.setting);
    expectRelative(f01, exact, c.tolerance[k], std::string(settingName(c.setting.method)) + " perpendicular h=" + std::to_string(heights[k]));
    // Reciprocity gives the other direction: A_2 F_21 = A_1 F_12.
    expectRelative(f10, exact / heights[k], c.tolerance[k], std::string(settingName(c.setting.method)) + " perpendicular reverse");
  }
}

void coaxialDisks(const Case& c) {
  const double distances[3] = {0.25, 1.0, 4.0};
  for (int k = 0; k < 3; ++k) {
    const double exact = test::coaxialDisks(1, 1, distances[k]);
    const auto [f01, f10] = twoPatchFormFactors(test::diskPolygon(1, 0, c.setting.method == FormFactorKind::Hemicube ? 24 : 48, true),
                                                test::diskPolygon(1, distances[k], c.setting.method == FormFactorKind::Hemicube ? 24 : 48, false), c.setting);
    expectRelative(f01, exact, c.tolerance[k], std::string(settingName(c.setting.method)) + " disks h=" + std::to_string(distances[k]));
    expectRelative(f10, exact, c.tolerance[k], std::string(settingName(c.setting.method)) + " disks reverse");
  }
}

// Analytic: 3 x 3 Gauss points per element, elements of edge 1/4 (disks: one
// patch of 46 triangles). Exact up to quadrature: errors 1e-8..3e-4.
TEST(AnalyticFormFactors, ParallelRectangles) { parallelRectangles({analytic(0.25), {1e-4, 1e-6, 1e-7}}); }
TEST(AnalyticFormFactors, PerpendicularRectangles) { perpendicularRectangles({analytic(0.25), {1e-3, 1e-6, 1e-6}}); }
TEST(AnalyticFormFactors, CoaxialDisks) { coaxialDisks({analytic(2.0), {1e-3, 1e-5, 1e-6}}); }
TEST(AnalyticFormFactors, CubeFaces) {
  const auto [opposite, ignored] = twoPatchFormFactors(floorSquare(1), ceilingSquare(1, 1), analytic(0.25));
  const auto [adjacent, ignored2] = twoPatchFormFactors(floorSquare(1), wallRectangle(1, 1), analytic(0.25));
  EXPECT_NEAR(opposite, 0.1998248, 2e-7);
  EXPECT_NEAR(adjacent, 0.2000438, 5e-6);
}

// Hemicube: 256 pixels, elements of edge 1/8 (disks: edge 1/2). The point
// estimate at each centroid and pixel aliasing give errors of 0.01..2%; the
// disks (24-gons, edge 1: 176 elements) 0.2..2.6%, falling to 0.07..1% at edge 1/2.
TEST(HemicubeFormFactors, ParallelRectangles) { parallelRectangles({hemicube(0.125, 256), {1.5e-2, 5e-3, 2e-2}}); }
TEST(HemicubeFormFactors, PerpendicularRectangles) {
  perpendicularRectangles({hemicube(0.125, 256), {3e-2, 2e-3, 1e-3}});
}
TEST(HemicubeFormFactors, CoaxialDisks) { coaxialDisks({hemicube(1.0, 256), {3.5e-2, 1.5e-2, 3e-3}}); }
TEST(HemicubeFormFactors, CubeFaces) {
  const auto [opposite, ignored] = twoPatchFormFactors(floorSquare(1), ceilingSquare(1, 1), hemicube(0.125, 256));
  const auto [adjacent, ignored2] = twoPatchFormFactors(floorSquare(1), wallRectangle(1, 1), hemicube(0.125, 256));
  EXPECT_NEAR(opposite, 0.1998248, 0.1998248 * 5e-3);
  EXPECT_NEAR(adjacent, 0.2000438, 0.2000438 * 2e-3);
}

// Raycast: 64 sample pairs per element pair, elements of edge 1/4. Without
// occluders F is the exact kernel at receiver points (radiosity/raycast.cpp),
// so what is left is quadrature error: 3e-9..3e-5.
TEST(RaycastFormFactors, ParallelRectangles) { parallelRectangles({raycast(0.25, 64), {2e-5, 1e-6, 1e-7}}); }
TEST(RaycastFormFactors, PerpendicularRectangles) {
  perpendicularRectangles({raycast(0.25, 64), {1e-4, 1e-5, 1e-5}});
}
TEST(RaycastFormFactors, CoaxialDisks) { coaxialDisks({raycast(2.0, 64), {1e-5, 3e-6, 1e-6}}); }

// What a progress bar is advanced by: every row once, from whichever thread
// computed it, and the matrix the same as without a listener.
TEST(FormFactorMatrix, RowsDoneCountsEveryRowOnce) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = 0.125;
  addPolygonPatch(mesh, floorSquare(1), 0, 0, limits);
  addPolygonPatch(mesh, ceilingSquare(1, 1), 0, 1, limits);
  ASSERT_EQ(mesh.size(), 128u);
  Result<std::unique_ptr<FormFactorMethod>> method = makeFormFactorMethod(FormFactorKind::Analytic, mesh, FormFactorOptions{});
  ASSERT_TRUE(method.ok());
  std::atomic<std::size_t> rows{0}, calls{0};
  FormFactorCounters counted, plain;
  const FormFactorMatrix f = computeFormFactorMatrix(*method.value(), mesh.size(), counted, [&](std::size_t done) {
    EXPECT_GT(done, 0u);
    rows += done;
    ++calls;
  });
  EXPECT_EQ(rows.load(), mesh.size());
  EXPECT_GE(calls.load(), 1u);
  const FormFactorMatrix reference = computeFormFactorMatrix(*method.value(), mesh.size(), plain);
  for (std::size_t i = 0; i < mesh.size(); ++i)
    for (std::size_t j = 0; j < mesh.size(); ++j) ASSERT_EQ(f(i, j), reference(i, j)) << i << " " << j;
}

}  // namespace
}  // namespace penumbra
