#include "raytrace/embree_csg.h"

#include "engine/scene_loader.h"
#include "raytrace/embree_scene.h"

#include <embree3/rtcore.h>
#include <gtest/gtest.h>

namespace penumbra {
namespace {

/// A bare Embree scene holding only the CSG geometry, so the unit is tested without EmbreeScene.
class CsgOnly {
 public:
  explicit CsgOnly(const Scene& scene) {
    device_ = rtcNewDevice(nullptr);
    scene_ = rtcNewScene(device_);
    Result<std::unique_ptr<EmbreeCsg>> csg = makeEmbreeCsg(scene, Bounds3(Vec3(-1e4f), Vec3(1e4f)));
    EXPECT_TRUE(csg.ok()) << (csg.ok() ? "" : csg.error().message);
    if (!csg.ok()) return;
    csg_ = std::move(csg).value();
    attachEmbreeCsg(device_, scene_, 0, *csg_);
    rtcCommitScene(scene_);
  }
  ~CsgOnly() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  CsgOnly(const CsgOnly&) = delete;
  CsgOnly& operator=(const CsgOnly&) = delete;

  /// Embree's closest hit: t, or infinity on a miss; the shading record in `shading`.
  float trace(const Ray& ray, CsgShading* shading = nullptr) const {
    RTCRayHit rh{};
    rh.ray.org_x = ray.origin.x;
    rh.ray.org_y = ray.origin.y;
    rh.ray.org_z = ray.origin.z;
    rh.ray.dir_x = ray.direction.x;
    rh.ray.dir_y = ray.direction.y;
    rh.ray.dir_z = ray.direction.z;
    rh.ray.tnear = ray.tMin;
    rh.ray.tfar = ray.tMax;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return kInfinity;
    if (shading) *shading = csgShading(*csg_, ray, rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v);
    return rh.ray.tfar;
  }

  bool occluded(const Ray& ray) const {
    RTCRay r{};
    r.org_x = ray.origin.x;
    r.org_y = ray.origin.y;
    r.org_z = ray.origin.z;
    r.dir_x = ray.direction.x;
    r.dir_y = ray.direction.y;
    r.dir_z = ray.direction.z;
    r.tnear = ray.tMin;
    r.tfar = ray.tMax;
    r.mask = 0xFFFFFFFFu;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcOccluded1(scene_, &context, &r);
    return r.tfar < 0.0f;
  }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::unique_ptr<EmbreeCsg> csg_;
};

/// Box [-1,1]^3 minus the unit sphere's... a box with a spherical cavity of radius 0.5,
/// moved to x = 10, and a lens (two unit spheres 1.5 apart, intersected) at the origin.
Scene twoTrees() {
  Scene scene;
  scene.addMaterial("box", Material{});
  scene.addMaterial("cavity", Material{});
  CsgTree cavity;
  cavity.name = "cavity";
  cavity.addOperation(CsgOp::Difference, {cavity.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}), cavity.addShape(Sphere{Vec3(0.0f), 0.5f}, {}, 1)},
                      0);
  cavity.transformSubtree(cavity.root, Transform::translate(Vec3(10, 0, 0)));
  scene.csgs.push_back(cavity);
  CsgTree lens;
  lens.name = "lens";
  lens.addOperation(CsgOp::Intersection, {lens.addShape(Sphere{Vec3(0.0f), 1.0f}), lens.addShape(Sphere{Vec3(1.5f, 0, 0), 1.0f})}, 0);
  scene.csgs.push_back(lens);
  return scene;
}

TEST(EmbreeCsg, HitsEachTreeWithItsSurface) {
  const Scene scene = twoTrees();
  const CsgOnly embree(scene);
  // The lens spans x in [0.5, 1] on the axis.
  CsgShading s{};
  EXPECT_NEAR(embree.trace(Ray{Vec3(-5, 0, 0), 0.0f, Vec3(1, 0, 0)}, &s), 5.5f, 1e-5f);
  EXPECT_NEAR(s.p.x, 0.5f, 1e-5f);
  EXPECT_NEAR(s.ng.x, -1.0f, 1e-5f);
  // The box at x = 10: from inside its cavity the ray meets the cavity wall,
  // whose normal points into the cavity (out of the solid), with the cavity's material.
  EXPECT_NEAR(embree.trace(Ray{Vec3(10, 0, 0), 0.0f, Vec3(0, 1, 0)}, &s), 0.5f, 1e-5f);
  EXPECT_NEAR(s.ng.y, -1.0f, 1e-5f);
  EXPECT_EQ(s.material, 1u);
  EXPECT_NEAR(s.p.y, 0.5f, 1e-5f);
  EXPECT_GT(s.pError.x, 0.0f);  // a bound, if a small one
  EXPECT_LT(s.pError.x, 1e-4f);
  // From outside along the axis: the box's face at x = 9, then (tMin past it) the cavity at x = 9.5.
  EXPECT_NEAR(embree.trace(Ray{Vec3(5, 0, 0), 0.0f, Vec3(1, 0, 0)}, &s), 4.0f, 1e-5f);
  EXPECT_EQ(s.material, 0u);
  EXPECT_NEAR(embree.trace(Ray{Vec3(5, 0, 0), 4.1f, Vec3(1, 0, 0)}), 4.5f, 1e-5f);
  EXPECT_EQ(embree.trace(Ray{Vec3(5, 3, 0), 0.0f, Vec3(1, 0, 0)}), kInfinity);
}

TEST(EmbreeCsg, OcclusionRespectsTheExtent) {
  const Scene scene = twoTrees();
  const CsgOnly embree(scene);
  EXPECT_TRUE(embree.occluded(Ray{Vec3(-5, 0, 0), 0.0f, Vec3(1, 0, 0), 6.0f}));
  EXPECT_FALSE(embree.occluded(Ray{Vec3(-5, 0, 0), 0.0f, Vec3(1, 0, 0), 5.4f}));
  // Through the gap between lens and box there is nothing.
  EXPECT_FALSE(embree.occluded(Ray{Vec3(5, -5, 0), 0.0f, Vec3(0, 1, 0), kInfinity}));
}

TEST(EmbreeCsg, UnevaluableTreeIsReported) {
  Scene scene;
  scene.addMaterial("m", Material{});
  CsgTree bad;
  bad.name = "lonely";
  bad.addOperation(CsgOp::Difference, {bad.addShape(Sphere{}, {}, 0)});
  scene.csgs.push_back(bad);
  const auto csg = makeEmbreeCsg(scene, Bounds3(Vec3(-1.0f), Vec3(1.0f)));
  ASSERT_FALSE(csg.ok());
  EXPECT_NE(csg.error().message.find("lonely"), std::string::npos);
}

TEST(EmbreeCsg, BoundsFollowTheOperation) {
  const Scene scene = twoTrees();
  const auto csg = makeEmbreeCsg(scene, Bounds3(Vec3(-1e4f), Vec3(1e4f)));
  ASSERT_TRUE(csg.ok());
  EXPECT_NEAR(csg.value()->worldBounds[0].lower.x, 9.0f, 1e-4f);  // a difference: its first operand's box
  EXPECT_NEAR(csg.value()->worldBounds[1].lower.x, 0.5f, 1e-4f);  // an intersection: the overlap
  EXPECT_NEAR(csg.value()->worldBounds[1].upper.x, 1.0f, 1e-4f);
}

TEST(EmbreeCsg, EmbreeSceneTracesTreesBesideShapes) {
  Scene scene = twoTrees();
  scene.shapes.push_back({Sphere{Vec3(0, 5, 0), 1.0f}, {}, 0, "plain sphere"});
  const auto built = EmbreeScene::build(scene);
  ASSERT_TRUE(built.ok()) << built.error().message;
  const EmbreeScene& embree = *built.value();
  RayHit hit;
  // From inside the box's cavity up: the cavity wall, as a CSG surface with the cavity's material.
  const Ray up{Vec3(10, 0, 0), 0.0f, Vec3(0, 1, 0), kInfinity};
  ASSERT_TRUE(embree.intersect(up, hit));
  SurfaceHit s = embree.surface(up, hit);
  EXPECT_EQ(s.kind, SurfaceKind::Csg);
  EXPECT_EQ(s.object, 0u);
  EXPECT_EQ(s.material, 1u);
  EXPECT_NEAR(s.t, 0.5f, 1e-5f);
  EXPECT_TRUE(s.frontFace);  // the wall faces into the cavity, towards the ray
  // The lens, then the plain sphere above it.
  const Ray right{Vec3(-5, 0, 0), 0.0f, Vec3(1, 0, 0), kInfinity};
  ASSERT_TRUE(embree.intersect(right, hit));
  s = embree.surface(right, hit);
  EXPECT_EQ(s.kind, SurfaceKind::Csg);
  EXPECT_EQ(s.object, 1u);
  EXPECT_NEAR(s.p.x, 0.5f, 1e-5f);
  const Ray down{Vec3(0, 10, 0), 0.0f, Vec3(0, -1, 0), kInfinity};
  ASSERT_TRUE(embree.intersect(down, hit));
  EXPECT_EQ(embree.surface(down, hit).kind, SurfaceKind::Shape);
  EXPECT_TRUE(embree.occluded(Ray{Vec3(-5, 0, 0), 0.0f, Vec3(1, 0, 0), 6.0f}));
  EXPECT_FALSE(embree.occluded(Ray{Vec3(-5, 0, 0), 0.0f, Vec3(1, 0, 0), 5.4f}));
}

TEST(EmbreeCsg, ShowcaseSceneLoadsAndTraces) {
  Diagnostics diagnostics;
  const Result<Scene> scene = loadScene(PENUMBRA_SOURCE_DIR "/scenes/csg.json", diagnostics);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  ASSERT_EQ(scene->csgs.size(), 4u);
  const auto built = EmbreeScene::build(scene.value());
  ASSERT_TRUE(built.ok()) << built.error().message;
  // Rays from the camera's eye towards each tree's placement: some hit that
  // tree (others pass through its holes), and every CSG hit faces the eye.
  const Vec3 centres[4] = {Vec3(-4.5f, 0, 0), Vec3(-1.5f, 0.4f, 0.5f), Vec3(1.5f, 0, 0), Vec3(4.5f, 0, 0)};
  for (std::uint32_t i = 0; i < 4; ++i) {
    int hits = 0;
    for (int a = -2; a <= 2; ++a)
      for (int b = -2; b <= 2; ++b) {
        const Vec3 target = centres[i] + Vec3(0.3f * a, 0.3f * b, 0.0f);
        const Ray ray{scene->camera.eye, 0.0f, target - scene->camera.eye, kInfinity};
        RayHit hit;
        if (!built.value()->intersect(ray, hit)) continue;
        const SurfaceHit s = built.value()->surface(ray, hit);
        if (s.kind != SurfaceKind::Csg) continue;
        EXPECT_TRUE(s.frontFace) << scene->csgs[s.object].name;
        if (s.object == i) ++hits;
      }
    EXPECT_GT(hits, 5) << scene->csgs[i].name;
  }
}

}  // namespace
}  // namespace penumbra
