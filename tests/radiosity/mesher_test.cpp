#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "engine/scene_loader.h"
#include "radiosity/mesher.h"

namespace penumbra {
namespace {

double totalArea(const RadiosityMesh& mesh) {
  double a = 0.0;
  for (const Element& e : mesh.elements) a += e.area;
  return a;
}

/// Inside a patch every interior edge is used by exactly two elements, in
/// opposite directions, and boundary edges once: no cracks, no T-junctions.
void expectConforming(const RadiosityMesh& mesh, const Patch& p, std::size_t boundaryEdges) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::uint32_t e = p.firstElement; e < p.firstElement + p.elementCount; ++e) {
    const Element& el = mesh.elements[e];
    for (std::uint32_t k = 0; k < el.vertexCount; ++k)
      ++directed[{el.vertices[k], el.vertices[(k + 1) % el.vertexCount]}];
  }
  std::size_t boundary = 0;
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1);
    if (!directed.count({edge.second, edge.first})) ++boundary;
  }
  EXPECT_EQ(boundary, boundaryEdges);
}

TEST(Mesher, QuadSplitByArea) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementArea = 1.0;
  addPolygonPatch(mesh, {{0, 0, 0}, {4, 0, 0}, {4, 2, 0}, {0, 2, 0}}, 3, 0, limits);
  ASSERT_EQ(mesh.size(), 8u);  // 4 x 2 unit squares
  EXPECT_EQ(mesh.vertices.size(), 15u);
  EXPECT_NEAR(totalArea(mesh), 8.0, 1e-12);
  for (const Element& e : mesh.elements) {
    EXPECT_NEAR(e.area, 1.0, 1e-12);
    EXPECT_EQ(e.normal, DVec3(0, 0, 1));
    EXPECT_EQ(e.material, 3u);
  }
  EXPECT_EQ(mesh.elements[0].centroid, DVec3(0.5, 0.5, 0));
  expectConforming(mesh, mesh.patches[0], 12);
}

TEST(Mesher, QuadSplitByEdge) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = 0.3;
  addPolygonPatch(mesh, {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}, 0, 0, limits);
  EXPECT_EQ(mesh.size(), 16u);  // ceil(1 / 0.3) = 4 per side
  for (const Element& e : mesh.elements) EXPECT_EQ(e.normal, DVec3(0, 1, 0));
  expectConforming(mesh, mesh.patches[0], 16);
}

TEST(Mesher, TrapezoidCellsWithinArea) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementArea = 0.05;
  addPolygonPatch(mesh, {{0, 0, 0}, {3, 0, 0}, {2, 1, 0}, {1, 1, 0}}, 0, 0, limits);
  EXPECT_NEAR(totalArea(mesh), 2.0, 1e-12);
  for (const Element& e : mesh.elements) EXPECT_LE(e.area, 0.05 * (1 + 1e-9));
}

TEST(Mesher, TriangleSplitSharesVertices) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = 1.0;
  addPolygonPatch(mesh, {{0, 0, 0}, {3, 0, 0}, {0, 3, 0}}, 0, 0, limits);
  // Longest edge 3 sqrt(2): k = 5, 25 triangles over 21 vertices.
  EXPECT_EQ(mesh.size(), 25u);
  EXPECT_EQ(mesh.vertices.size(), 21u);
  EXPECT_NEAR(totalArea(mesh), 4.5, 1e-12);
  for (const Element& e : mesh.elements) EXPECT_NEAR(e.normal.z, 1.0, 1e-12);
  expectConforming(mesh, mesh.patches[0], 15);
}

TEST(Mesher, PolygonTrianglesShareTheirDiagonals) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = 0.5;
  // A regular hexagon: four triangles, split alike, their shared diagonals split once.
  std::vector<DVec3> hexagon;
  for (int k = 0; k < 6; ++k) hexagon.emplace_back(std::cos(k * 3.14159265358979 / 3), std::sin(k * 3.14159265358979 / 3), 0);
  addPolygonPatch(mesh, hexagon, 0, 0, limits);
  EXPECT_NEAR(totalArea(mesh), 1.5 * std::sqrt(3.0), 1e-9);
  const std::uint32_t k = 4;  // longest triangle edge is a long diagonal of length 2
  expectConforming(mesh, mesh.patches[0], 6 * k);
}

TEST(Mesher, CornellBoxIdsInSceneOrder) {
  Diagnostics diagnostics;
  Result<Scene> scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json", diagnostics);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  const RadiosityMesh mesh = buildRadiosityMesh(scene.value(), MeshingLimits::from(scene->radiosity), diagnostics);
  ASSERT_EQ(mesh.patches.size(), scene->polygons.size());
  std::uint32_t next = 0;
  for (std::size_t p = 0; p < mesh.patches.size(); ++p) {
    const Patch& patch = mesh.patches[p];
    EXPECT_EQ(patch.object, p);
    EXPECT_EQ(patch.firstElement, next);
    next += patch.elementCount;
    EXPECT_NEAR(patch.area, scene->polygons[p].area(), 1e-6 * patch.area);
    for (std::uint32_t e = patch.firstElement; e < patch.firstElement + patch.elementCount; ++e) {
      EXPECT_LE(mesh.elements[e].area, 2500.0 * (1 + 1e-6));
      EXPECT_GT(glm::dot(mesh.elements[e].normal, DVec3(scene->polygons[p].normal())), 0.999);
    }
  }
  EXPECT_EQ(next, mesh.size());
}

}  // namespace
}  // namespace penumbra
