#include <gtest/gtest.h>

#include "radiosity/display.h"

namespace penumbra {
namespace {

TEST(Display, VertexRadiosityIsTheAreaWeightedMean) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = 1.0;
  addPolygonPatch(mesh, {{0, 0, 0}, {3, 0, 0}, {3, 1, 0}, {0, 1, 0}}, 0, 0, limits);  // three unit squares in a row
  ASSERT_EQ(mesh.size(), 3u);
  const std::vector<DVec3> b{DVec3(1.0), DVec3(3.0), DVec3(8.0)};
  const std::vector<DVec3> v = vertexRadiosity(mesh, b);
  // Vertices in grid order: (0,0) (1,0) (2,0) (3,0) then the top row.
  EXPECT_DOUBLE_EQ(v[0].x, 1.0);
  EXPECT_DOUBLE_EQ(v[1].x, 2.0);
  EXPECT_DOUBLE_EQ(v[2].x, 5.5);
  EXPECT_DOUBLE_EQ(v[3].x, 8.0);
  EXPECT_DOUBLE_EQ(v[5].x, 2.0);
}

Camera lookingDownMinusZ(int size) {
  Camera c;
  c.eye = Vec3(0.0f);
  c.lookAt = Vec3(0, 0, -1);
  c.up = Vec3(0, 1, 0);
  c.fovY = radians(90.0f);
  c.width = c.height = size;
  return c;
}

TEST(Display, UniformPatchShowsRadianceBOverPi) {
  RadiosityMesh mesh;
  // Facing the camera (+z), covering x in [-1, 1] and y in [0, 1] at distance 1: the upper half of a 90-degree view.
  addPolygonPatch(mesh, {{-1, 0, -1}, {1, 0, -1}, {1, 1, -1}, {-1, 1, -1}}, 0, 0, {});
  const std::vector<DVec3> vertexB(mesh.vertices.size(), DVec3(kPi, 2 * kPi, 0.0));
  const Image img = renderRadiosityImage(mesh, vertexB, lookingDownMinusZ(16), 1);
  EXPECT_NEAR(img.at(8, 2).x, 1.0f, 1e-5f);  // row 2 is near the top of the picture
  EXPECT_NEAR(img.at(8, 2).y, 2.0f, 1e-5f);
  EXPECT_EQ(img.at(8, 13), Rgb(0.0f));  // the lower half sees nothing
}

TEST(Display, GouraudInterpolatesLinearly) {
  RadiosityMesh mesh;
  addPolygonPatch(mesh, {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}}, 0, 0, {});
  // B linear in x: pi (x + 1) at the corners, so radiance x + 1 across the picture.
  std::vector<DVec3> vertexB;
  for (const DVec3& v : mesh.vertices) vertexB.push_back(DVec3(kPi * (v.x + 1.0)));
  const Image img = renderRadiosityImage(mesh, vertexB, lookingDownMinusZ(8), 1);
  for (int x = 0; x < 8; ++x) EXPECT_NEAR(img.at(x, 3).x, (x + 0.5) / 4.0, 1e-5) << x;
}

TEST(Display, BackFacesAreNotShown) {
  RadiosityMesh mesh;
  addPolygonPatch(mesh, {{-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {1, -1, -1}}, 0, 0, {});  // facing away
  const std::vector<DVec3> vertexB(mesh.vertices.size(), DVec3(1.0));
  const Image img = renderRadiosityImage(mesh, vertexB, lookingDownMinusZ(8), 1);
  for (const Rgb& p : img.pixels) EXPECT_EQ(p, Rgb(0.0f));
}

}  // namespace
}  // namespace penumbra
