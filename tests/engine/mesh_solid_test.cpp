#include "engine/mesh_solid.h"

#include <gtest/gtest.h>

namespace penumbra {
namespace {

/// The unit right tetrahedron, wound counter-clockwise seen from outside: volume 1/6.
TriangleMesh tetrahedron() {
  TriangleMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

TEST(MeshSolid, ClosedTetrahedronHasNoProblemAndItsVolume) {
  const TriangleMesh m = tetrahedron();
  EXPECT_EQ(closedMeshProblem(m), "");
  EXPECT_NEAR(signedVolume(m), 1.0 / 6.0, 1e-12);
}

TEST(MeshSolid, SplitVerticesAreJudgedByPosition) {
  // Every triangle with its own three vertices, as files with per-face normals store them.
  const TriangleMesh shared = tetrahedron();
  TriangleMesh split;
  for (std::uint32_t i : shared.indices) {
    split.indices.push_back(std::uint32_t(split.positions.size()));
    split.positions.push_back(shared.positions[i]);
  }
  EXPECT_EQ(closedMeshProblem(split), "");
}

TEST(MeshSolid, MissingTriangleIsAHole) {
  TriangleMesh m = tetrahedron();
  m.indices.resize(9);
  const std::string p = closedMeshProblem(m);
  EXPECT_NE(p.find("belongs to 1 triangle"), std::string::npos) << p;
  EXPECT_NE(p.find("hole"), std::string::npos) << p;
}

TEST(MeshSolid, FlippedTriangleIsInconsistent) {
  TriangleMesh m = tetrahedron();
  std::swap(m.indices[10], m.indices[11]);
  const std::string p = closedMeshProblem(m);
  EXPECT_NE(p.find("inconsistent orientation"), std::string::npos) << p;
}

TEST(MeshSolid, ThirdFaceOnAnEdgeIsNonManifold) {
  TriangleMesh m = tetrahedron();
  m.positions.push_back(Vec3(-1, -1, 0));
  m.indices.insert(m.indices.end(), {0, 1, 4});  // a fin on the edge (0,0,0)-(1,0,0)
  const std::string p = closedMeshProblem(m);
  EXPECT_NE(p.find("from (0, 0, 0) to (1, 0, 0) belongs to 3 triangles"), std::string::npos) << p;
}

TEST(MeshSolid, ReversedWindingNegatesTheVolume) {
  TriangleMesh m = tetrahedron();
  reverseWinding(m);
  EXPECT_EQ(closedMeshProblem(m), "");
  EXPECT_NEAR(signedVolume(m), -1.0 / 6.0, 1e-12);
}

}  // namespace
}  // namespace penumbra
