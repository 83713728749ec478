// Analytic shapes and CSG solids as radiosity patches: total areas against
// closed forms within what the tessellation tolerance allows (facets are
// inscribed: a facet within t of a sphere of radius r keeps at least a
// fraction 1 - 2t/r of the area it stands for), materials per surface, and
// a furnace: the cavity of a box minus a sphere is a closed enclosure whose
// inward-facing facets reach B = E / (1 - rho).
#include "radiosity/mesher_solids.h"

#include <gtest/gtest.h>

#include <cmath>

#include "radiosity/pipeline.h"

namespace penumbra {
namespace {

constexpr double kPi = 3.14159265358979323846;

double totalArea(const RadiosityMesh& mesh) {
  double a = 0.0;
  for (const Element& e : mesh.elements) a += e.area;
  return a;
}

RadiosityMesh meshOf(const Scene& scene, double tolerance, Diagnostics& diagnostics) {
  MeshingLimits limits;
  limits.tessellationTolerance = tolerance;
  return buildRadiosityMesh(scene, limits, diagnostics);
}

TEST(MesherSolids, SphereAreaWithinTheTessellationTolerance) {
  for (const double tolerance : {0.05, 0.01, 0.002}) {
    Scene scene;
    const MaterialId white = scene.addMaterial("white", Material{});
    // Radius 2, but given as radius 1 scaled by 2: the tolerance is the world's.
    scene.shapes.push_back({Sphere{Vec3(0.0f), 1.0f}, Transform::translate(Vec3(3, 0, 0)) * Transform::scale(Vec3(2.0f)),
                            white, "ball"});
    Diagnostics diagnostics;
    const RadiosityMesh mesh = meshOf(scene, tolerance, diagnostics);
    const double exact = 4.0 * kPi * 4.0;
    const double area = totalArea(mesh);
    EXPECT_LE(area, exact) << tolerance;
    EXPECT_GE(area, exact * (1.0 - 2.0 * tolerance / 2.0)) << tolerance;
    ASSERT_FALSE(mesh.patches.empty());
    EXPECT_EQ(mesh.patches.front().source, PatchSource::Shape);
    for (const Element& e : mesh.elements) {
      EXPECT_EQ(e.material, white);
      EXPECT_GT(glm::dot(e.normal, e.centroid - DVec3(3, 0, 0)), 0.0);  // facing out
    }
  }
}

TEST(MesherSolids, BoxAndCylinderAreas) {
  Scene scene;
  const MaterialId white = scene.addMaterial("white", Material{});
  scene.shapes.push_back({Box{Vec3(0.0f), Vec3(1, 2, 3)}, Transform::rotate(0.4f, Vec3(0, 1, 1)), white, "box"});
  Diagnostics diagnostics;
  MeshingLimits limits;
  limits.maxElementArea = 0.25;
  const RadiosityMesh boxes = buildRadiosityMesh(scene, limits, diagnostics);
  EXPECT_NEAR(totalArea(boxes), 2.0 * (1 * 2 + 2 * 3 + 3 * 1), 1e-4);
  EXPECT_EQ(boxes.patches.size(), 6u);
  for (const Element& e : boxes.elements) EXPECT_LE(e.area, 0.25 * (1 + 1e-9));

  // A cylinder of radius 1, height 2: 2 pi r h + 2 pi r^2, curved side and caps inscribed.
  Scene tube;
  tube.addMaterial("white", Material{});
  tube.shapes.push_back({Cylinder{Vec3(0.0f), 1.0f, Vec3(0, 2, 0)}, {}, 0, "tube"});
  const double tolerance = 0.005;
  const double area = totalArea(meshOf(tube, tolerance, diagnostics));
  const double exact = 2 * kPi * 2 + 2 * kPi;
  EXPECT_LE(area, exact);
  EXPECT_GE(area, exact * (1.0 - 2.0 * tolerance));
}

TEST(MesherSolids, PlanesAreSkippedWithAWarning) {
  Scene scene;
  scene.addMaterial("white", Material{});
  scene.shapes.push_back({Plane{Vec3(0, 1, 0), 0.0f}, {}, 0, "floor"});
  Diagnostics diagnostics;
  const RadiosityMesh mesh = meshOf(scene, 0.01, diagnostics);
  EXPECT_EQ(mesh.size(), 0u);
  EXPECT_EQ(diagnostics.count("radiosity.plane"), 1u);
}

/// [-1, 1]^3 minus the sphere of radius r about the origin, box and cavity in two materials.
Scene boxWithCavity(double r, Material box, Material cavity) {
  Scene scene;
  const MaterialId b = scene.addMaterial("box", box);
  const MaterialId c = scene.addMaterial("cavity", cavity);
  CsgTree t;
  t.name = "box with cavity";
  t.addOperation(CsgOp::Difference, {t.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}, {}, b),
                                     t.addShape(Sphere{Vec3(0.0f), float(r)}, {}, c)});
  scene.csgs.push_back(t);
  return scene;
}

// What the meshing bar is advanced by: each shape and tree once, the
// skipped plane included, so the bar ends at its total.
TEST(MesherSolids, SolidsDoneCountsEveryShapeAndTreeOnce) {
  Scene scene = boxWithCavity(0.5, Material{}, Material{});
  scene.shapes.push_back({Sphere{Vec3(3, 0, 0), 1.0f}, {}, 0, "ball"});
  scene.shapes.push_back({Plane{Vec3(0, 1, 0), -2.0f}, {}, 0, "floor"});
  scene.polygons.push_back({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, 0, "not a solid"});
  Diagnostics diagnostics;
  std::size_t done = 0;
  const RadiosityMesh mesh =
      buildRadiosityMesh(scene, MeshingLimits{}, diagnostics, [&done](std::size_t count) { done += count; });
  EXPECT_EQ(done, 3u);  // two shapes and one tree
  EXPECT_GT(mesh.size(), 1u);
}

TEST(MesherSolids, CsgAreaAndMaterialsPerSurface) {
  const double r = 0.6, tolerance = 0.004;
  const Scene scene = boxWithCavity(r, Material{}, Material{});
  Diagnostics diagnostics;
  const RadiosityMesh mesh = meshOf(scene, tolerance, diagnostics);
  double boxArea = 0.0, cavityArea = 0.0;
  for (const Element& e : mesh.elements) {
    if (e.material == 0) {
      boxArea += e.area;
      EXPECT_GT(glm::dot(e.normal, e.centroid), 0.0);  // the outside faces out
    } else {
      cavityArea += e.area;
      EXPECT_LT(glm::dot(e.normal, e.centroid), 0.0);  // the cavity's wall faces into the cavity
    }
  }
  EXPECT_NEAR(boxArea, 24.0, 1e-4);
  const double sphere = 4.0 * kPi * r * r;
  EXPECT_LE(cavityArea, sphere);
  EXPECT_GE(cavityArea, sphere * (1.0 - 2.0 * tolerance / r));
  ASSERT_FALSE(mesh.patches.empty());
  EXPECT_EQ(mesh.patches.back().source, PatchSource::Csg);
}

TEST(MesherSolids, FurnaceInsideACsgCavity) {
  // Every facet of the cavity emits L_e = 1 (E = pi) and reflects rho = 0.5;
  // the cavity is closed, so each of its facets sees only the others: B = E / (1 - rho).
  Material glow;
  glow.diffuse = Rgb(0.5f);
  glow.emission = Rgb(1.0f);
  const Scene scene = boxWithCavity(0.8, Material{}, glow);
  RadiosityOptions o;
  o.settings.tessellationTolerance = 0.08;
  o.settings.formFactors = FormFactorKind::Hemicube;
  o.settings.hemicubeResolution = 128;
  o.settings.solver = SolverKind::Jacobi;
  o.settings.tolerance = 1e-8;
  o.settings.maxIterations = 1000;
  Diagnostics diagnostics;
  const Result<RadiosityResult> r = solveRadiosity(scene, o, diagnostics);
  ASSERT_TRUE(r.ok()) << r.error().message;
  int cavity = 0;
  for (std::size_t i = 0; i < r.value().mesh.size(); ++i) {
    if (r.value().mesh.elements[i].material != 1) continue;
    ++cavity;
    EXPECT_NEAR(r.value().solution.radiosity[i].x, kPi / (1.0 - 0.5), 0.01 * 2.0 * kPi) << "element " << i;
  }
  EXPECT_GT(cavity, 20);
}

}  // namespace
}  // namespace penumbra
