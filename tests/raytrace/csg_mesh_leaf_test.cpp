// A closed triangle mesh as a CSG leaf through Embree: hits on the mesh cube
// with a spherical dimple in its top face against hand-computed distances,
// normals and materials (the image of it is in csg_render_test.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "raytrace/csg_mesh_scenes.h"
#include "raytrace/embree_scene.h"

namespace penumbra::test {
namespace {

TEST(CsgMeshLeafRender, EmbreeHitsOnTheDimpledMeshCube) {
  const Scene scene = dimpledCube();
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
  ASSERT_TRUE(built.ok()) << built.error().message;
  const EmbreeScene& embree = *built.value();
  // Straight down through the top face at x = z = 0.1: the top face at y = 1, from y = 3.
  RayHit hit;
  ASSERT_TRUE(embree.intersect(Ray{Vec3(0.1f, 3.0f, 0.1f), 0.0f, Vec3(0, -1, 0), kInfinity}, hit));
  EXPECT_NEAR(hit.t, 2.0f, 1e-5f);
  SurfaceHit s = embree.surface(Ray{Vec3(0.1f, 3.0f, 0.1f), 0.0f, Vec3(0, -1, 0), kInfinity}, hit);
  EXPECT_EQ(s.material, 0u);
  EXPECT_NEAR(s.ng.y, 1.0f, 1e-6f);
  // Down the dimple's axis: the bottom of the dimple at y = 0.7, the sphere's surface facing up.
  const Ray axis{Vec3(0.5f, 3.0f, 0.5f), 0.0f, Vec3(0, -1, 0), kInfinity};
  ASSERT_TRUE(embree.intersect(axis, hit));
  EXPECT_NEAR(hit.t, 3.0f - (1.0f - kDimpleRadius), 1e-5f);
  s = embree.surface(axis, hit);
  EXPECT_EQ(s.material, 1u);
  EXPECT_NEAR(s.ng.y, 1.0f, 1e-5f);
  // Sideways through the cube at y = 0.5, under the dimple: the -x face at x = 0 from x = -1.
  ASSERT_TRUE(embree.intersect(Ray{Vec3(-1.0f, 0.5f, 0.5f), 0.0f, Vec3(1, 0, 0), kInfinity}, hit));
  EXPECT_NEAR(hit.t, 1.0f, 1e-5f);
  // A shadow ray from inside the dimple out through its opening is not blocked.
  EXPECT_FALSE(embree.occluded(Ray{Vec3(0.5f, 0.8f, 0.5f), 0.0f, Vec3(0, 1, 0), kInfinity}));
  EXPECT_TRUE(embree.occluded(Ray{Vec3(0.5f, 0.5f, 0.5f), 0.0f, Vec3(0, 1, 0), kInfinity}));
}

}  // namespace
}  // namespace penumbra::test
