#include "raytrace/embree_csg.h"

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

}  // namespace
}  // namespace penumbra
