#include <gtest/gtest.h>

#include "engine/setting_names.h"
#include "radiosity/embree_visibility.h"
#include "radiosity/form_factors.h"
#include "radiosity/mesher.h"
#include "view_factors.h"

namespace penumbra {
namespace {

/// Two unit squares facing each other 1 apart, and optionally a square
/// occluder of half-width `blocker` between them at height 0.5.
Scene facingSquares(float blocker) {
  Scene scene;
  const MaterialId white = scene.addMaterial("white", Material{Rgb(0.5f)});
  scene.polygons.push_back({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, white, "bottom"});
  scene.polygons.push_back({{{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}}, white, "top"});
  if (blocker > 0.0f) {
    const float lo = 0.5f - blocker, hi = 0.5f + blocker;
    scene.polygons.push_back({{{lo, lo, 0.5f}, {hi, lo, 0.5f}, {hi, hi, 0.5f}, {lo, hi, 0.5f}}, white, "blocker"});
  }
  return scene;
}

TEST(EmbreeVisibility, BlockedAndClearSegments) {
  const Scene scene = facingSquares(0.25f);
  Result<std::unique_ptr<EmbreeVisibility>> v = EmbreeVisibility::build(scene);
  ASSERT_TRUE(v.ok()) << v.error().message;
  const DVec3 up(0, 0, 1), down(0, 0, -1);
  EXPECT_FALSE(v.value()->visible({0.5, 0.5, 0}, up, {0.5, 0.5, 1}, down));   // through the blocker
  EXPECT_TRUE(v.value()->visible({0.05, 0.05, 0}, up, {0.05, 0.05, 1}, down));  // beside it
  // Segments ending on the surfaces they start from are not blocked by them.
  EXPECT_TRUE(v.value()->visible({0.9, 0.9, 0}, up, {0.95, 0.95, 1}, down));
}

TEST(EmbreeVisibility, FullyBlockedPairHasNoFormFactor) {
  for (FormFactorKind method : {FormFactorKind::Analytic, FormFactorKind::Raycast}) {
    const Scene scene = facingSquares(0.75f);  // the blocker overhangs both squares
    Result<std::unique_ptr<EmbreeVisibility>> v = EmbreeVisibility::build(scene);
    ASSERT_TRUE(v.ok()) << v.error().message;
    Diagnostics diagnostics;
    const RadiosityMesh mesh = buildRadiosityMesh(scene, {}, diagnostics);
    FormFactorOptions options;
    options.visibility = v.value().get();
    Result<std::unique_ptr<FormFactorMethod>> m = makeFormFactorMethod(method, mesh, options);
    ASSERT_TRUE(m.ok());
    FormFactorCounters counters;
    const FormFactorMatrix f = computeFormFactorMatrix(*m.value(), mesh.size(), counters);
    EXPECT_EQ(f(0, 1), 0.0f) << settingName(method);
    EXPECT_EQ(f(1, 0), 0.0f) << settingName(method);
    // The blocker faces up: the top square sees its front, more of it than it
    // saw of the bottom square; the bottom square sees only its back.
    EXPECT_GT(f(1, 2), test::parallelRectangles(1, 1, 1)) << settingName(method);
    EXPECT_EQ(f(0, 2), 0.0f) << settingName(method);
    EXPECT_GT(counters.rays, 0u);
  }
}

TEST(EmbreeVisibility, HalfBlockedPairIsWeighted) {
  // A blocker of half-width 0.25 hides the middle quarter of each square's
  // view; F must fall between 0 and the unoccluded value, and both methods agree.
  const Scene open = facingSquares(0.0f);
  const Scene blocked = facingSquares(0.25f);
  Result<std::unique_ptr<EmbreeVisibility>> v = EmbreeVisibility::build(blocked);
  ASSERT_TRUE(v.ok()) << v.error().message;
  Diagnostics diagnostics;
  MeshingLimits limits;
  limits.maxElementEdge = 0.25;
  const RadiosityMesh mesh = buildRadiosityMesh(blocked, limits, diagnostics);
  double result[2];
  int k = 0;
  for (FormFactorKind method : {FormFactorKind::Analytic, FormFactorKind::Raycast}) {
    FormFactorOptions options;
    options.visibility = v.value().get();
    options.raycastSamples = 64;
    Result<std::unique_ptr<FormFactorMethod>> m = makeFormFactorMethod(method, mesh, options);
    FormFactorCounters counters;
    const FormFactorMatrix f = computeFormFactorMatrix(*m.value(), mesh.size(), counters);
    result[k++] = patchFormFactor(mesh, f, 0, 1);
  }
  const double unoccluded = test::parallelRectangles(1, 1, 1);
  EXPECT_LT(result[0], 0.9 * unoccluded);
  EXPECT_GT(result[0], 0.3 * unoccluded);
  EXPECT_NEAR(result[1], result[0], 0.05 * result[0]);
}

}  // namespace
}  // namespace penumbra
