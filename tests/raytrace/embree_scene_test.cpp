// EmbreeScene against hand-computed intersections: analytic shapes (also
// under rotation and scaling), triangle meshes and their instances, polygons,
// packets against single rays, and rays that must never reach Embree.
#include "raytrace/embree_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "raytrace/test_scenes.h"

namespace penumbra::test {
namespace {

constexpr float kTol = 1e-4f;

std::unique_ptr<EmbreeScene> buildOrDie(const Scene& scene) {
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
  EXPECT_TRUE(built.ok()) << (built.ok() ? "" : built.error().message);
  return built.ok() ? std::move(built).value() : nullptr;
}

Ray rayFrom(Vec3 origin, Vec3 direction) { return {origin, 0.0f, direction, kInfinity}; }

void expectVecNear(const Vec3& a, const Vec3& b, float tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

/// Traces `ray` through a scene holding only `shape` and checks t, the unit
/// world normal (from both RayHit and SurfaceHit) and the point.
void expectShapeHit(const Shape& shape, const Transform& w, const Ray& ray, float t, Vec3 normal) {
  Scene scene;
  addShape(scene, shape, addDiffuse(scene, "white", Rgb(0.5f)), w);
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  RayHit hit;
  ASSERT_TRUE(es->intersect(ray, hit));
  EXPECT_NEAR(hit.t, t, kTol * std::max(1.0f, t));
  expectVecNear(glm::normalize(hit.ng), normal, kTol, "RayHit::ng");
  const SurfaceHit s = es->surface(ray, hit);
  expectVecNear(s.ng, normal, kTol, "SurfaceHit::ng");
  expectVecNear(s.ns, normal, kTol, "SurfaceHit::ns");
  expectVecNear(s.p, ray.at(t), kTol * std::max(1.0f, t), "SurfaceHit::p");
  EXPECT_EQ(s.kind, SurfaceKind::Shape);
  EXPECT_EQ(s.frontFace, glm::dot(ray.direction, normal) < 0.0f);
  EXPECT_TRUE(isFinite(s.pError));
  EXPECT_GE(s.pError.x, 0.0f);
  EXPECT_TRUE(es->occluded(ray));
}

TEST(EmbreeScene, SphereHitMatchesClosedForm) {
  expectShapeHit(Sphere{Vec3(0, 0, -5), 1}, {}, rayFrom(Vec3(0), Vec3(0, 0, -1)), 4.0f, Vec3(0, 0, 1));
  // Off-centre: x = 0.5 meets the sphere at z = -5 + sqrt(0.75).
  expectShapeHit(Sphere{Vec3(0, 0, -5), 1}, {}, rayFrom(Vec3(0.5f, 0, 0), Vec3(0, 0, -1)), 5.0f - std::sqrt(0.75f),
                 Vec3(0.5f, 0, std::sqrt(0.75f)));
}

TEST(EmbreeScene, SphereUnderRotationAndScaleMatchesClosedForm) {
  // A unit sphere scaled by 2, turned about a skew axis, moved to (1, 2, -10): radius 2 there.
  const Transform w = Transform::translate(Vec3(1, 2, -10)) * Transform::rotate(radians(40), Vec3(1, 2, 3)) *
                      Transform::scale(Vec3(2));
  expectShapeHit(Sphere{Vec3(0), 1}, w, rayFrom(Vec3(1, 2, 0), Vec3(0, 0, -1)), 8.0f, Vec3(0, 0, 1));
  expectShapeHit(Sphere{Vec3(0), 1}, w, rayFrom(Vec3(2, 2, 0), Vec3(0, 0, -1)), 10.0f - std::sqrt(3.0f),
                 Vec3(0.5f, 0, std::sqrt(3.0f) / 2));
  // An ellipsoid with semi-axes (1, 1, 4), turned about its own axis: x = 0.5
  // meets it at z/4 = sqrt(0.75); the normal is the gradient (x, y, z / 16).
  const Transform e = Transform::translate(Vec3(0, 0, -10)) * Transform::rotate(radians(37), Vec3(0, 0, 1)) *
                      Transform::scale(Vec3(1, 1, 4));
  const float z = 4.0f * std::sqrt(0.75f);
  expectShapeHit(Sphere{Vec3(0), 1}, e, rayFrom(Vec3(0.5f, 0, 0), Vec3(0, 0, -1)), 10.0f - z,
                 glm::normalize(Vec3(0.5f, 0, z / 16)));
}

TEST(EmbreeScene, BoxHitMatchesClosedForm) {
  expectShapeHit(Box{Vec3(-1), Vec3(1)}, {}, rayFrom(Vec3(0, 0, 5), Vec3(0, 0, -1)), 4.0f, Vec3(0, 0, 1));
  expectShapeHit(Box{Vec3(-1), Vec3(1)}, {}, rayFrom(Vec3(0.3f, -4, 0.2f), Vec3(0, 1, 0)), 3.0f, Vec3(0, -1, 0));
  // Starting inside: the exit face.
  expectShapeHit(Box{Vec3(-1), Vec3(1)}, {}, rayFrom(Vec3(0), Vec3(1, 0, 0)), 1.0f, Vec3(1, 0, 0));
}

TEST(EmbreeScene, BoxUnderRotationAndScaleMatchesClosedForm) {
  // Scale x by 3, then turn 90 degrees about y (x goes to -z): world z spans [-13, -7], x spans [-1, 1].
  const Transform w = Transform::translate(Vec3(0, 0, -10)) * Transform::rotate(radians(90), Vec3(0, 1, 0)) *
                      Transform::scale(Vec3(3, 1, 1));
  expectShapeHit(Box{Vec3(-1), Vec3(1)}, w, rayFrom(Vec3(0), Vec3(0, 0, -1)), 7.0f, Vec3(0, 0, 1));
  expectShapeHit(Box{Vec3(-1), Vec3(1)}, w, rayFrom(Vec3(-10, 0, -10), Vec3(1, 0, 0)), 9.0f, Vec3(-1, 0, 0));
}

TEST(EmbreeScene, CylinderHitMatchesClosedForm) {
  const Cylinder c{Vec3(0), 1.0f, Vec3(0, 2, 0)};
  expectShapeHit(c, {}, rayFrom(Vec3(5, 1, 0), Vec3(-1, 0, 0)), 4.0f, Vec3(1, 0, 0));
  expectShapeHit(c, {}, rayFrom(Vec3(0.2f, 5, 0), Vec3(0, -1, 0)), 3.0f, Vec3(0, 1, 0));
  // Turned so that its axis runs along +z, halved: radius 0.5, caps at z = -5 and -4.
  const Transform w = Transform::translate(Vec3(0, 0, -5)) * Transform::rotate(radians(90), Vec3(1, 0, 0)) *
                      Transform::scale(Vec3(0.5f));
  expectShapeHit(c, w, rayFrom(Vec3(0), Vec3(0, 0, -1)), 4.0f, Vec3(0, 0, 1));
  expectShapeHit(c, w, rayFrom(Vec3(3, 0, -4.5f), Vec3(-1, 0, 0)), 2.5f, Vec3(1, 0, 0));
}

TEST(EmbreeScene, ConeHitMatchesClosedForm) {
  // Radius 1 at y = 0 to a point at y = 2: radius 0.5 at y = 1, side normal (2, 1) / sqrt 5 in (r, y).
  const Cone c{Vec3(0), 1.0f, Vec3(0, 2, 0), 0.0f};
  const Vec3 side = glm::normalize(Vec3(2, 1, 0));
  expectShapeHit(c, {}, rayFrom(Vec3(5, 1, 0), Vec3(-1, 0, 0)), 4.5f, side);
  expectShapeHit(c, {}, rayFrom(Vec3(0.1f, -3, 0), Vec3(0, 1, 0)), 3.0f, Vec3(0, -1, 0));
  // Doubled, turned about its own axis, moved: base radius 2 at y = -1, apex at y = 3; radius 1 at y = 1.
  const Transform w = Transform::translate(Vec3(0, -1, -6)) * Transform::rotate(radians(25), Vec3(0, 1, 0)) *
                      Transform::scale(Vec3(2));
  expectShapeHit(c, w, rayFrom(Vec3(5, 1, -6), Vec3(-1, 0, 0)), 4.0f, side);
}

TEST(EmbreeScene, PlaneHitMatchesClosedForm) {
  const Plane ground{Vec3(0, 1, 0), 0.0f};
  expectShapeHit(ground, {}, rayFrom(Vec3(0, 3, 0), glm::normalize(Vec3(1, -1, 0))), 3.0f * std::sqrt(2.0f),
                 Vec3(0, 1, 0));
  // Turned 90 degrees about z (+y goes to -x), scaled, moved to x = 2: the solid is x >= 2.
  const Transform w = Transform::translate(Vec3(2, 0, 0)) * Transform::rotate(radians(90), Vec3(0, 0, 1)) *
                      Transform::scale(Vec3(3));
  expectShapeHit(ground, w, rayFrom(Vec3(0), Vec3(1, 0, 0)), 2.0f, Vec3(-1, 0, 0));
}

TEST(EmbreeScene, PlaneIsHitFarBeyondTheRestOfTheScene) {
  // The plane's box must not clip it near the other objects: a shallow ray
  // meets y = 0 a thousand scene sizes away.
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.5f));
  addShape(scene, Plane{Vec3(0, 1, 0), 0.0f}, white);
  addShape(scene, Sphere{Vec3(-2, 0.5f, 0), 0.5f}, white);
  scene.camera.eye = Vec3(0, 1, 2);
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  RayHit hit;
  const Vec3 d = glm::normalize(Vec3(1000, -1, 0));
  ASSERT_TRUE(es->intersect(rayFrom(Vec3(0, 1, 0), d), hit));
  EXPECT_NEAR(hit.t, 1.0f / -d.y, 1e-2f);
  EXPECT_EQ(hit.primId, 0u);
}

TEST(EmbreeScene, TwoInstancesOfOneMeshAreHitAndStoredOnce) {
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.5f));
  const MaterialId red = addDiffuse(scene, "red", Rgb(0.5f, 0, 0));
  scene.meshes.push_back(unitSquareMesh());
  // A: moved to z = -5, facing +z. B: doubled, turned to face -z, moved to (3, 0, -8).
  scene.meshInstances.push_back({0, Transform::translate(Vec3(0, 0, -5)), white, "a"});
  scene.meshInstances.push_back({0,
                                 Transform::translate(Vec3(3, 0, -8)) * Transform::rotate(radians(180), Vec3(0, 1, 0)) *
                                     Transform::scale(Vec3(2)),
                                 red, "b"});
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  EXPECT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(es->uniqueTriangles(), 2u);
  EXPECT_EQ(es->instancedTriangles(), 4u);
  EXPECT_EQ(es->memory().sharedBytes, 4 * sizeof(Vec3) + 6 * sizeof(std::uint32_t)) << "the mesh read in place, once";

  RayHit a, b;
  const Ray ra = rayFrom(Vec3(0.2f, 0.1f, 0), Vec3(0, 0, -1));
  const Ray rb = rayFrom(Vec3(3.9f, -0.9f, 0), Vec3(0, 0, -1));  // inside B's 2 x 2 square, not A's
  ASSERT_TRUE(es->intersect(ra, a));
  ASSERT_TRUE(es->intersect(rb, b));
  EXPECT_NEAR(a.t, 5.0f, kTol);
  EXPECT_NEAR(b.t, 8.0f, kTol);
  EXPECT_NE(a.instId, RayHit::kNone);
  EXPECT_NE(a.instId, b.instId);

  const SurfaceHit sa = es->surface(ra, a), sb = es->surface(rb, b);
  EXPECT_EQ(sa.object, 0u);
  EXPECT_EQ(sb.object, 1u);
  EXPECT_EQ(sa.material, white);
  EXPECT_EQ(sb.material, red);
  expectVecNear(sa.ng, Vec3(0, 0, 1), kTol, "A faces +z");
  expectVecNear(sb.ng, Vec3(0, 0, -1), kTol, "B was turned to face -z");
  EXPECT_TRUE(sa.frontFace);
  EXPECT_FALSE(sb.frontFace);
  expectVecNear(sa.p, Vec3(0.2f, 0.1f, -5), kTol, "A's point");
  expectVecNear(sb.p, Vec3(3.9f, -0.9f, -8), kTol, "B's point");
  // The error bound covers the distance from the true plane.
  EXPECT_LE(std::fabs(sa.p.z + 5.0f), sa.pError.z);
  EXPECT_LE(std::fabs(sb.p.z + 8.0f), sb.pError.z);

  RayHit miss;
  EXPECT_FALSE(es->intersect(rayFrom(Vec3(1.5f, 0, 0), Vec3(0, 0, -1)), miss)) << "between the two squares";
}

TEST(EmbreeScene, SingleIdentityInstanceGoesStraightIntoTheTopLevel) {
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.5f));
  TriangleMesh mesh = unitSquareMesh();
  mesh.normals = {glm::normalize(Vec3(-1, 0, 1)), glm::normalize(Vec3(1, 0, 1)), glm::normalize(Vec3(1, 0, 1)),
                  glm::normalize(Vec3(-1, 0, 1))};
  scene.meshes.push_back(std::move(mesh));  // a copy would drop the padding
  scene.meshInstances.push_back({0, Transform{}, white, "only"});
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  RayHit hit;
  const Ray ray = rayFrom(Vec3(0.25f, 0, 3), Vec3(0, 0, -1));
  ASSERT_TRUE(es->intersect(ray, hit));
  EXPECT_EQ(hit.instId, RayHit::kNone);
  EXPECT_NEAR(hit.t, 3.0f, kTol);
  const SurfaceHit s = es->surface(ray, hit);
  expectVecNear(s.ng, Vec3(0, 0, 1), kTol, "flat normal");
  // x = 0.25 is three quarters of the way from the left normals to the right ones.
  expectVecNear(s.ns, glm::normalize(0.25f * glm::normalize(Vec3(-1, 0, 1)) + 0.75f * glm::normalize(Vec3(1, 0, 1))),
                kTol, "interpolated normal");
  EXPECT_EQ(s.kind, SurfaceKind::Mesh);
}

TEST(EmbreeScene, QuadPolygonHitAtItsCentreKnowsItsFrontFace) {
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.5f));
  addDiffuse(scene, "unused", Rgb(0.1f));
  addPolygon(scene, {{-1, -1, -3}, {1, -1, -3}, {1, 1, -3}, {-1, 1, -3}}, white);
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  const Ray front = rayFrom(Vec3(0), Vec3(0, 0, -1));
  const Ray back = rayFrom(Vec3(0, 0, -6), Vec3(0, 0, 1));
  RayHit hf, hb;
  ASSERT_TRUE(es->intersect(front, hf));
  ASSERT_TRUE(es->intersect(back, hb));
  EXPECT_NEAR(hf.t, 3.0f, kTol);
  EXPECT_NEAR(hb.t, 3.0f, kTol);
  const SurfaceHit sf = es->surface(front, hf), sb = es->surface(back, hb);
  EXPECT_TRUE(sf.frontFace);
  EXPECT_FALSE(sb.frontFace);
  expectVecNear(sf.ng, Vec3(0, 0, 1), 0.0f, "(v1 - v0) x (v2 - v0)");
  expectVecNear(sf.p, Vec3(0, 0, -3), kTol, "centre");
  EXPECT_EQ(sf.kind, SurfaceKind::Polygon);
  EXPECT_EQ(sf.object, 0u);
  EXPECT_EQ(sf.material, white);
  EXPECT_LT(sf.primitive, 2u);
}

TEST(EmbreeScene, ConcavePolygonIsTriangulatedWithoutFillingItsNotch) {
  // An L: the square [0,2]^2 without its top-right quarter, at z = -1.
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.5f));
  addPolygon(scene, {{0, 0, -1}, {2, 0, -1}, {2, 1, -1}, {1, 1, -1}, {1, 2, -1}, {0, 2, -1}}, white);
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  EXPECT_EQ(es->uniqueTriangles(), 4u);
  RayHit hit;
  EXPECT_TRUE(es->intersect(rayFrom(Vec3(0.5f, 1.5f, 0), Vec3(0, 0, -1)), hit));
  EXPECT_TRUE(es->intersect(rayFrom(Vec3(1.5f, 0.5f, 0), Vec3(0, 0, -1)), hit));
  EXPECT_FALSE(es->intersect(rayFrom(Vec3(1.5f, 1.5f, 0), Vec3(0, 0, -1)), hit)) << "the notch";
}

Scene mixedScene() {
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.5f));
  scene.meshes.push_back(unitSquareMesh());
  scene.meshInstances.push_back({0, Transform::translate(Vec3(-0.6f, 0, -4)), white, "a"});
  scene.meshInstances.push_back({0, Transform::translate(Vec3(0.6f, 0.3f, -5)) * Transform::scale(Vec3(1.5f)), white, "b"});
  addPolygon(scene, {{-3, -1, -8}, {3, -1, -8}, {3, 2, -8}, {-3, 2, -8}}, white);
  addShape(scene, Sphere{Vec3(0, -0.6f, -3), 0.4f}, white);
  addShape(scene, Box{Vec3(0.8f, 0.8f, -3.5f), Vec3(1.2f, 1.2f, -3)}, white,
           Transform::rotate(radians(10), Vec3(0, 0, 1)));
  return scene;
}

TEST(EmbreeScene, PacketsAgreeWithSingleRays) {
  const Scene scene = mixedScene();
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  int hits = 0, misses = 0;
  for (int by = 0; by < 32; by += 4) {
    for (int bx = 0; bx < 32; bx += 4) {
      Ray rays[16];
      bool active[16];
      for (int i = 0; i < 16; ++i) {
        const float x = (float(bx + (i & 3)) + 0.5f) / 32.0f * 2.0f - 1.0f;
        const float y = (float(by + (i >> 2)) + 0.5f) / 32.0f * 2.0f - 1.0f;
        rays[i] = rayFrom(Vec3(0), Vec3(x, y, -1.0f));
        active[i] = (i % 7) != 3;  // some lanes off
      }
      RayHit packet[16];
      es->intersect16(rays, active, packet);
      bool blocked[16];
      es->occluded16(rays, active, blocked);
      for (int i = 0; i < 16; ++i) {
        if (!active[i]) {
          EXPECT_FALSE(packet[i].hit());
          EXPECT_FALSE(blocked[i]);
          continue;
        }
        RayHit single;
        const bool hit = es->intersect(rays[i], single);
        ASSERT_EQ(packet[i].hit(), hit) << "lane " << i << " of block " << bx << "," << by;
        EXPECT_EQ(blocked[i], hit);
        EXPECT_EQ(es->occluded(rays[i]), hit);
        if (!hit) {
          ++misses;
          continue;
        }
        ++hits;
        EXPECT_NEAR(packet[i].t, single.t, 1e-5f * single.t);
        EXPECT_EQ(packet[i].geomId, single.geomId);
        EXPECT_EQ(packet[i].primId, single.primId);
        EXPECT_EQ(packet[i].instId, single.instId);
      }
    }
  }
  EXPECT_GT(hits, 50);
  EXPECT_GT(misses, 50);
}

TEST(EmbreeScene, OcclusionPacketsOverInstancesAndShapesReturn) {
  // Seven shadow rays that never returned from Embree 3.13.5's coherent
  // occlusion traversal on a scene with two instances and two user primitives.
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.5f));
  addShape(scene, Sphere{Vec3(1.5f, 1, 2), 1}, white);
  addShape(scene, Box{Vec3(-0.6f), Vec3(0.6f)}, white,
           Transform::translate(Vec3(3.5f, 0.6f, 3)) * Transform::rotate(radians(30), Vec3(0, 1, 0)));
  scene.meshes.push_back(unitSquareMesh());
  scene.meshInstances.push_back({0, Transform::translate(Vec3(2.5f, 2.5f, 0.01f)), white, "a"});
  scene.meshInstances.push_back({0, Transform::translate(Vec3(1, 3.5f, 0.01f)) * Transform::scale(Vec3(0.5f)), white, "b"});
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  const Vec2 origins[7] = {{0.133233413f, 1.60697758f}, {0.124974117f, 1.46966565f}, {0.270534188f, 1.62852168f},
                           {0.143632501f, 1.51210594f}, {0.307131767f, 1.51270056f}, {0.0378878191f, 1.36069465f},
                           {0.192203015f, 1.35186362f}};
  Ray rays[16];
  bool active[16] = {};
  for (int i = 0; i < 7; ++i) {
    const Vec3 o(origins[i], 0.0f);
    rays[i] = Ray{o, 0.0f, Vec3(4) - o, 0.9999f};
    active[i] = true;
  }
  bool blocked[16];
  es->occluded16(rays, active, blocked);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(blocked[i], es->occluded(rays[i])) << "lane " << i;
}

TEST(EmbreeScene, InvalidRaysAreCountedAndMissWithoutReachingEmbree) {
  const Scene scene = mixedScene();
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  RayHit hit;
  EXPECT_FALSE(es->intersect(rayFrom(Vec3(nan, 0, 0), Vec3(0, 0, -1)), hit));
  EXPECT_FALSE(hit.hit());
  EXPECT_FALSE(es->intersect(rayFrom(Vec3(0), Vec3(0, kInfinity, -1)), hit));
  EXPECT_FALSE(es->occluded(rayFrom(Vec3(0), Vec3(0))));  // no direction at all
  EXPECT_FALSE(es->occluded(Ray{Vec3(0), nan, Vec3(0, 0, -1), kInfinity}));
  EXPECT_EQ(es->invalidRays(), 4u);

  Ray rays[16];
  bool active[16];
  for (int i = 0; i < 16; ++i) {
    rays[i] = rayFrom(Vec3(0), Vec3(0, -0.15f, -1));  // all aimed at the sphere
    active[i] = true;
  }
  rays[2].origin.y = nan;
  rays[9].direction.x = -kInfinity;
  RayHit hits[16];
  es->intersect16(rays, active, hits);
  bool blocked[16];
  es->occluded16(rays, active, blocked);
  for (int i = 0; i < 16; ++i) {
    const bool bad = i == 2 || i == 9;
    EXPECT_EQ(hits[i].hit(), !bad) << "lane " << i;
    EXPECT_EQ(blocked[i], !bad) << "lane " << i;
  }
  EXPECT_EQ(es->invalidRays(), 8u);
}

TEST(EmbreeScene, RayExtentIsRespected) {
  Scene scene;
  addShape(scene, Sphere{Vec3(0, 0, -5), 1}, addDiffuse(scene, "white", Rgb(0.5f)));
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  RayHit hit;
  EXPECT_FALSE(es->intersect(Ray{Vec3(0), 0.0f, Vec3(0, 0, -1), 3.9f}, hit)) << "stops short of the sphere";
  EXPECT_FALSE(es->occluded(Ray{Vec3(0), 0.0f, Vec3(0, 0, -1), 3.9f}));
  ASSERT_TRUE(es->intersect(Ray{Vec3(0), 4.5f, Vec3(0, 0, -1), kInfinity}, hit)) << "starts inside: the far side";
  EXPECT_NEAR(hit.t, 6.0f, kTol);
  EXPECT_EQ(es->invalidRays(), 0u);
}

TEST(EmbreeScene, BadMeshIndexIsAnErrorNamingTheMesh) {
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.5f));
  TriangleMesh mesh = unitSquareMesh();
  mesh.name = "broken.obj";
  mesh.indices[4] = 7;
  scene.meshes.push_back(std::move(mesh));
  scene.meshInstances.push_back({0, Transform{}, white, "x"});
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
  ASSERT_FALSE(built.ok());
  EXPECT_NE(built.error().message.find("broken.obj"), std::string::npos) << built.error().message;
}

TEST(EmbreeScene, UnpaddedPositionsAreCopiedNotOverread) {
  Scene scene;
  const MaterialId white = addDiffuse(scene, "white", Rgb(0.5f));
  TriangleMesh mesh = unitSquareMesh();
  mesh.positions.shrink_to_fit();
  scene.meshes.push_back(std::move(mesh));
  scene.meshInstances.push_back({0, Transform{}, white, "x"});
  if (scene.meshes[0].positions.capacity() > scene.meshes[0].positions.size()) GTEST_SKIP() << "shrink_to_fit kept slack";
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  EXPECT_GE(es->memory().ownBytes, 4 * sizeof(Vec3)) << "a padded copy";
  RayHit hit;
  EXPECT_TRUE(es->intersect(rayFrom(Vec3(0, 0, 1), Vec3(0, 0, -1)), hit));
}

TEST(EmbreeScene, MemoryMonitorSeesTheBvh) {
  const Scene scene = mixedScene();
  auto es = buildOrDie(scene);
  ASSERT_TRUE(es);
  const EmbreeMemory m = es->memory();
  EXPECT_GT(m.embreeBytes, 0u);
  EXPECT_GE(m.embreePeakBytes, m.embreeBytes);
  EXPECT_EQ(m.total(), m.embreeBytes + m.ownBytes + m.sharedBytes);
}

}  // namespace
}  // namespace penumbra::test
