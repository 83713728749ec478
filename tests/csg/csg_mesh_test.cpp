#include "csg/csg_mesh.h"

#include <gtest/gtest.h>

#include "csg_test_trees.h"
#include "mesh_checks.h"

namespace penumbra {
namespace {

using namespace csg_test;

struct Measured {
  double area, volume;
  bool closed;
  std::string why;
  std::size_t triangles;
};

Measured measure(const CsgTree& tree, double tolerance) {
  Result<TriangleMesh> mesh = csgMesh(tree, tolerance);
  EXPECT_TRUE(mesh.ok());
  if (!mesh) return {};
  Measured m{meshArea(mesh.value()), meshVolume(mesh.value()), false, {}, mesh->triangleCount()};
  m.closed = isClosedAndOriented(mesh.value(), &m.why);
  return m;
}

/// Closed, and converging on the closed forms: facets inscribed within the
/// tolerance miss a volume about proportional to it, so quartering the
/// tolerance must cut the errors by well over half, and they end small.
void expectConverges(const CsgTree& tree, double area, double volume, const char* what) {
  double lastAreaError = 1e30, lastVolumeError = 1e30;
  for (double tolerance : {0.02, 0.005, 0.00125}) {
    const Measured m = measure(tree, tolerance);
    EXPECT_TRUE(m.closed) << what << " at tolerance " << tolerance << ": " << m.why;
    const double areaError = std::fabs(m.area - area) / area, volumeError = std::fabs(m.volume - volume) / volume;
    EXPECT_LT(areaError, lastAreaError * 0.4 + 1e-9) << what << " area at tolerance " << tolerance;
    EXPECT_LT(volumeError, lastVolumeError * 0.4 + 1e-9) << what << " volume at tolerance " << tolerance;
    lastAreaError = areaError;
    lastVolumeError = volumeError;
  }
  EXPECT_LT(lastAreaError, 1e-2) << what;
  EXPECT_LT(lastVolumeError, 1e-2) << what;
}

TEST(CsgMesh, BoxMinusSphereConverges) {
  CsgTree t;
  t.addOperation(CsgOp::Difference,
                 {t.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}, {}, 0), t.addShape(Sphere{Vec3(0.0f), 0.6f}, {}, 1)});
  // A closed cavity: the box's surface plus the sphere's; the volume between.
  expectConverges(t, 24.0 + 4.0 * kPiD * 0.36, 8.0 - sphereVolume(0.6), "box minus sphere");
}

TEST(CsgMesh, LensConverges) {
  // Each unit sphere contributes a cap of height r - d/2 = 0.25, area 2 pi r h.
  expectConverges(twoSpheres(CsgOp::Intersection), 2.0 * 2.0 * kPiD * 0.25, lensVolume(1.0, kSeparation), "lens");
}

TEST(CsgMesh, UnionOfOverlappingBoxesIsExact) {
  CsgTree t;
  t.addOperation(CsgOp::Union, {t.addShape(Box{Vec3(0.0f), Vec3(2.0f)}, {}, 0),
                                t.addShape(Box{Vec3(1.0f), Vec3(3.0f)}, {}, 0)});
  const Measured m = measure(t, 0.01);
  EXPECT_TRUE(m.closed) << m.why;
  EXPECT_NEAR(m.volume, 8.0 + 8.0 - 1.0, 1e-9);
  EXPECT_NEAR(m.area, 2.0 * (24.0 - 3.0), 1e-9);  // each box loses three unit squares inside the other
}

TEST(CsgMesh, TouchingBoxesLoseTheSharedFace) {
  CsgTree t;
  t.addOperation(CsgOp::Union, {t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, 0),
                                t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, Transform::translate(Vec3(1, 0, 0)), 0)});
  const Measured m = measure(t, 0.01);
  EXPECT_TRUE(m.closed) << m.why;
  EXPECT_NEAR(m.volume, 2.0, 1e-9);
  EXPECT_NEAR(m.area, 10.0, 1e-9);  // the 2x1x1 box: no face left between the two
}

TEST(CsgMesh, CoplanarDifferenceAndSelfDifference) {
  CsgTree t;
  t.addOperation(CsgOp::Difference, {t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, 0),
                                     t.addShape(Box{Vec3(0.5f, 0, 0), Vec3(1.5f, 1, 1)}, {}, 1)});
  Measured m = measure(t, 0.01);
  EXPECT_TRUE(m.closed) << m.why;
  EXPECT_NEAR(m.volume, 0.5, 1e-9);
  EXPECT_NEAR(m.area, 2.0 * 1.0 + 4.0 * 0.5, 1e-9);

  CsgTree same;
  same.addOperation(CsgOp::Difference, {same.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, 0),
                                        same.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, 0)});
  m = measure(same, 0.01);
  EXPECT_EQ(m.triangles, 0u);
}

TEST(CsgMesh, SmallCasesHaveNoSelfIntersections) {
  CsgTree drilled;
  drilled.addOperation(CsgOp::Difference,
                       {drilled.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}, {}, 0),
                        drilled.addShape(Cylinder{Vec3(0, -2, 0), 0.5f, Vec3(0, 2, 0)}, {}, 0)});
  Result<TriangleMesh> mesh = csgMesh(drilled, 0.1);
  ASSERT_TRUE(mesh.ok());
  std::string why;
  EXPECT_TRUE(isClosedAndOriented(mesh.value(), &why)) << why;
  EXPECT_EQ(selfIntersections(mesh.value()), 0);
  // At tolerance 0.1 a circle of radius 0.5 needs chords of angle 2 acos(0.8) = 73.7 degrees at
  // most: 5 of them. The hole is a pentagonal prism 2 high: area (5/2) r^2 sin(72 degrees).
  EXPECT_NEAR(meshVolume(mesh.value()), 8.0 - 2.0 * 2.5 * 0.25 * std::sin(2.0 * kPiD / 5.0), 1e-6);

  Result<TriangleMesh> lens = csgMesh(twoSpheres(CsgOp::Intersection), 0.05);
  ASSERT_TRUE(lens.ok());
  EXPECT_TRUE(isClosedAndOriented(lens.value(), &why)) << why;
  EXPECT_EQ(selfIntersections(lens.value()), 0);
}

TEST(CsgMesh, MaterialsFollowTheSurfaces) {
  CsgTree t;
  t.addOperation(CsgOp::Difference,
                 {t.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}, {}, 4), t.addShape(Sphere{Vec3(0.0f), 0.5f}, {}, 9)});
  Result<TriangleMesh> mesh = csgMesh(t, 0.05);
  ASSERT_TRUE(mesh.ok());
  ASSERT_EQ(mesh->faceMaterials.size(), mesh->triangleCount());
  for (std::size_t i = 0; i < mesh->triangleCount(); ++i) {
    const Vec3 p = mesh->positions[mesh->indices[3 * i]];
    // Cavity triangles lie on the sphere of radius 0.5, box triangles on its faces.
    EXPECT_EQ(mesh->faceMaterials[i], glm::length(p) < 0.75f ? 9u : 4u);
  }
}

}  // namespace
}  // namespace penumbra
