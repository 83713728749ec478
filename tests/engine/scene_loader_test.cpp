#include "engine/scene_loader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engine/scene_loader_keys.h"
#include "engine/scene_loader_test_util.h"
#include "engine/setting_names.h"

namespace penumbra {
namespace {

using test::parse;
using test::sceneWith;

constexpr float kEps = 1e-5f;

void expectNear(const Vec3& a, const Vec3& b, float eps = kEps) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

Scene load(const std::string& json, Diagnostics& d) {
  Result<Scene> r = parse(json, d);
  if (!r.ok()) {
    ADD_FAILURE() << r.error().message;
    return {};
  }
  return std::move(r).value();
}

const std::string kUnitQuad = R"([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])";

TEST(SceneLoader, GoodSceneHasTheRightCounts) {
  const std::string json = sceneWith(
      R"({"type": "quad", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], "material": "white"},
{"type": "polygon", "vertices": [[0, 0, 1], [2, 0, 1], [2, 1, 1], [1, 1, 1], [1, 2, 1], [0, 2, 1]], "material": "red"},
{"type": "sphere", "center": [0, 0, -3], "radius": 0.5, "material": "white"},
{"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": "white"},
{"type": "cylinder", "base": [0, 0, 0], "top": [0, 2, 0], "radius": 0.25, "material": "white"},
{"type": "cone", "base": [0, 0, 0], "base_radius": 1, "top": [0, 1, 0], "material": "white"},
{"type": "plane", "point": [0, -1, 0], "normal": [0, 2, 0], "material": "white"},
{"type": "mesh", "file": "tetrahedron.obj", "material": "white"},
{"type": "quad", "name": "lamp", "vertices": [[0, 3, 0], [1, 3, 0], [1, 3, 1], [0, 3, 1]], "material": "lamp"})",
      R"("lights": [{"type": "point", "position": [0, 4, 0], "intensity": [10, 10, 10]},
{"type": "spot", "position": [0, 4, 0], "look_at": [0, 0, 0], "intensity": 5, "angle": 20, "falloff_start": 15},
{"type": "directional", "direction": [0, -2, 0], "irradiance": [1, 2, 3]}])");
  Diagnostics d;
  const Scene s = load(json, d);
  EXPECT_EQ(s.polygons.size(), 3u);  // the L-shaped polygon is planar and stays one patch
  EXPECT_EQ(s.shapes.size(), 5u);
  EXPECT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshInstances.size(), 1u);
  EXPECT_EQ(s.meshes[0].triangleCount(), 4u);
  EXPECT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materialNames, (std::vector<std::string>{"white", "red", "lamp"}));
  EXPECT_EQ(s.polygons[1].material, 1u);
  EXPECT_EQ(s.polygons[2].name, "lamp");
  EXPECT_EQ(s.polygons[0].name, "objects[0]");
  EXPECT_EQ(s.lights.points.size(), 1u);
  EXPECT_EQ(s.lights.spots.size(), 1u);
  EXPECT_EQ(s.lights.directionals.size(), 1u);
  EXPECT_EQ(s.sourcePath, test::kInlineScene);

  EXPECT_EQ(s.shapes[0].shape.kind, ShapeKind::Sphere);
  EXPECT_EQ(s.shapes[0].shape.sphere.center, Vec3(0, 0, -3));
  EXPECT_EQ(s.shapes[0].shape.sphere.radius, 0.5f);
  EXPECT_EQ(s.shapes[3].shape.kind, ShapeKind::Cone);
  EXPECT_EQ(s.shapes[3].shape.cone.topRadius, 0.0f);  // the default: a full cone
  EXPECT_EQ(s.shapes[4].shape.kind, ShapeKind::Plane);
  EXPECT_EQ(s.shapes[4].shape.plane.normal, Vec3(0, 1, 0));
  EXPECT_FLOAT_EQ(s.shapes[4].shape.plane.offset, -1.0f);  // dot(n, p) = -1 on the plane through (0, -1, 0)
  EXPECT_TRUE(s.shapes[0].worldFromObject.isIdentity());

  const SpotLight& spot = s.lights.spots[0];
  expectNear(spot.direction, Vec3(0, -1, 0));
  EXPECT_NEAR(spot.cosCutoff, std::cos(20.0 * 3.14159265358979 / 180.0), 1e-6);
  EXPECT_NEAR(spot.cosFalloffStart, std::cos(15.0 * 3.14159265358979 / 180.0), 1e-6);
  EXPECT_EQ(spot.intensity, Rgb(5.0f));
  expectNear(s.lights.directionals[0].direction, Vec3(0, -1, 0));
  EXPECT_EQ(s.lights.directionals[0].irradiance, Rgb(1, 2, 3));

  EXPECT_EQ(d.count("emitter-faces-nothing"), 0u);
  EXPECT_EQ(d.count("unused-material"), 0u);
  EXPECT_EQ(d.count("no-light"), 0u);
}

TEST(SceneLoader, CameraAndSettingsAreRead) {
  const std::string json = R"({"format": "penumbra/1",
"camera": {"eye": [1, 2, 3], "look_at": [1, 2, 0], "up": [0, 1, 0], "fov_y": 90, "resolution": [640, 480],
           "lens_radius": 0.1, "focus_distance": 2.5},
"render": {"spp": 64, "max_depth": 3, "seed": 42, "integrator": "path", "min_weight": 0.01, "light_samples": 4,
           "filter": {"type": "mitchell", "radius": 2}, "exposure": -1.5, "tone_map": "aces", "sampler": "sobol"},
"radiosity": {"max_element_area": 100, "max_element_edge": 5, "tessellation_tolerance": 0.25, "form_factors": "raycast",
              "hemicube_resolution": 128,
              "raycast_samples": 32, "solver": "southwell", "tolerance": 1e-3, "max_iterations": 50}})";
  Diagnostics d;
  const Scene s = load(json, d);
  EXPECT_EQ(s.camera.eye, Vec3(1, 2, 3));
  EXPECT_EQ(s.camera.lookAt, Vec3(1, 2, 0));
  EXPECT_FLOAT_EQ(s.camera.fovY, 3.14159265f / 2.0f);
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_EQ(s.camera.height, 480);
  EXPECT_FLOAT_EQ(s.camera.lensRadius, 0.1f);
  EXPECT_FLOAT_EQ(s.camera.focusDistance, 2.5f);
  EXPECT_EQ(s.render.spp, 64);
  EXPECT_EQ(s.render.maxDepth, 3);
  EXPECT_EQ(s.render.seed, 42u);
  EXPECT_EQ(s.render.integrator, "path");
  EXPECT_FLOAT_EQ(s.render.minWeight, 0.01f);
  EXPECT_EQ(s.render.lightSamples, 4);
  EXPECT_EQ(s.render.filter, FilterKind::Mitchell);
  EXPECT_FLOAT_EQ(s.render.filterRadius, 2.0f);
  EXPECT_FLOAT_EQ(s.render.exposure, -1.5f);
  EXPECT_EQ(s.render.toneMap, ToneMap::Aces);
  EXPECT_EQ(s.render.sampler, SamplerKind::Sobol);
  EXPECT_DOUBLE_EQ(s.radiosity.maxElementArea, 100.0);
  EXPECT_DOUBLE_EQ(s.radiosity.maxElementEdge, 5.0);
  EXPECT_DOUBLE_EQ(s.radiosity.tessellationTolerance, 0.25);
  EXPECT_EQ(s.radiosity.formFactors, FormFactorKind::Raycast);
  EXPECT_EQ(s.radiosity.hemicubeResolution, 128);
  EXPECT_EQ(s.radiosity.raycastSamples, 32);
  EXPECT_EQ(s.radiosity.solver, SolverKind::Southwell);
  EXPECT_DOUBLE_EQ(s.radiosity.tolerance, 1e-3);
  EXPECT_EQ(s.radiosity.maxIterations, 50);
}

TEST(SceneLoader, DefaultsWhereTheFileIsSilent) {
  Diagnostics d;
  const Scene s = load(R"({"format": "penumbra/1", "camera": {"eye": [0, 0, 7], "look_at": [0, 0, 3]}})", d);
  EXPECT_EQ(s.camera.width, 512);
  EXPECT_FLOAT_EQ(s.camera.fovY, 45.0f * 3.14159265f / 180.0f);
  EXPECT_FLOAT_EQ(s.camera.focusDistance, 4.0f);  // |look_at - eye|
  EXPECT_EQ(s.render.spp, RenderSettings{}.spp);
  EXPECT_EQ(s.radiosity.solver, RadiositySettings{}.solver);
  EXPECT_EQ(d.count("no-light"), 1u);
}

TEST(SceneLoader, MaterialFieldsDefaultToZero) {
  const std::string json = R"({"format": "penumbra/1", "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
"materials": {"glass": {"transmission": [1, 1, 1], "ior": 1.5, "absorption": [0.1, 0, 0]},
              "plastic": {"diffuse": 0.25, "specular": [0.5, 0.5, 0.5], "shininess": 60}}})";
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].diffuse, Rgb(0.0f));
  EXPECT_EQ(s.materials[0].emission, Rgb(0.0f));
  EXPECT_FLOAT_EQ(s.materials[0].ior, 1.5f);
  EXPECT_EQ(s.materials[0].absorption, Rgb(0.1f, 0, 0));
  EXPECT_EQ(s.materials[1].diffuse, Rgb(0.25f));  // one number is grey
  EXPECT_FLOAT_EQ(s.materials[1].shininess, 60.0f);
  EXPECT_FLOAT_EQ(s.materials[1].ior, 1.0f);
}

TEST(SceneLoader, TransformOrderIsTranslateRotateScale) {
  // (1, 0, 0) scaled by x2 -> (2, 0, 0), turned 90 degrees about z -> (0, 2, 0),
  // moved by (1, 0, 0) -> (1, 2, 0).
  const std::string json = sceneWith(R"({"type": "quad", "vertices": )" + kUnitQuad + R"(, "material": "white",
  "transform": {"translate": [1, 0, 0], "rotate": {"axis": [0, 0, 1], "degrees": 90}, "scale": [2, 1, 1]}})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.polygons.size(), 1u);
  expectNear(s.polygons[0].vertices[1], Vec3(1, 2, 0));
  expectNear(s.polygons[0].vertices[0], Vec3(1, 0, 0));
}

TEST(SceneLoader, ListedRotationsApplyInOrder) {
  // (1, 0, 0): first 90 degrees about z -> (0, 1, 0), then 90 about x -> (0, 0, 1).
  const std::string json = sceneWith(R"({"type": "quad", "vertices": )" + kUnitQuad + R"(, "material": "white",
  "transform": {"rotate": [{"axis": [0, 0, 1], "degrees": 90}, {"axis": [1, 0, 0], "degrees": 90}]}})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.polygons.size(), 1u);
  expectNear(s.polygons[0].vertices[1], Vec3(0, 0, 1));
}

TEST(SceneLoader, MatrixIsRowMajor) {
  const std::string json = sceneWith(R"({"type": "sphere", "material": "white",
  "transform": {"matrix": [[1, 0, 0, 5], [0, 1, 0, 6], [0, 0, 1, 7], [0, 0, 0, 1]]}})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.shapes.size(), 1u);
  expectNear(s.shapes[0].worldFromObject.point(Vec3(0)), Vec3(5, 6, 7));
  expectNear(s.shapes[0].worldFromObject.inverse().point(Vec3(5, 6, 7)), Vec3(0));
}

TEST(SceneLoader, GroupsComposeTransformsDownTheTree) {
  // world = T(10, 0, 0) * S(2) * Rz(90): the sphere's (1, 0, 0) goes to
  // (0, 1, 0), then (0, 2, 0), then (10, 2, 0); the quad skips the rotation.
  const std::string json = sceneWith(R"({"type": "group", "transform": {"translate": [10, 0, 0]}, "children": [
  {"type": "group", "transform": {"scale": 2}, "children": [
    {"type": "sphere", "material": "white", "transform": {"rotate": {"axis": [0, 0, 1], "degrees": 90}}},
    {"type": "quad", "vertices": )" + kUnitQuad + R"(, "material": "white"}]}]})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.shapes.size(), 1u);
  ASSERT_EQ(s.polygons.size(), 1u);
  expectNear(s.shapes[0].worldFromObject.point(Vec3(1, 0, 0)), Vec3(10, 2, 0));
  expectNear(s.polygons[0].vertices[1], Vec3(12, 0, 0));
  expectNear(s.polygons[0].vertices[2], Vec3(12, 2, 0));
  EXPECT_EQ(s.shapes[0].name, "objects[0].children[0].children[0]");
}

TEST(SceneLoader, GroupMaterialIsInheritedAndOverridden) {
  const std::string json = sceneWith(R"({"type": "group", "material": "red", "children": [
  {"type": "sphere"},
  {"type": "group", "children": [{"type": "box"}]},
  {"type": "sphere", "material": "white"}]})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.shapes.size(), 3u);
  EXPECT_EQ(s.shapes[0].material, 1u);
  EXPECT_EQ(s.shapes[1].material, 1u);
  EXPECT_EQ(s.shapes[2].material, 0u);
}

TEST(SceneLoader, MirroringTransformKeepsTheFrontFace) {
  // The quad faces +z. Mirroring x maps its normal (0, 0, 1) to M^-T n = (0, 0, 1):
  // the front still faces +z although the mirrored vertices run clockwise.
  const std::string json = sceneWith(R"({"type": "quad", "vertices": )" + kUnitQuad +
                                     R"(, "material": "white", "transform": {"scale": [-1, 1, 1]}})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.polygons.size(), 1u);
  expectNear(s.polygons[0].normal(), Vec3(0, 0, 1));
}

TEST(SceneLoader, ConcavePolygonStartsAtAConvexCorner) {
  // Listed from a reflex corner: v1 = (1, 1) turns the wrong way, so the
  // loader rotates the list for Polygon::normal() to be the front.
  const std::string json = sceneWith(
      R"({"type": "polygon", "vertices": [[2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0], [0, 0, 0], [2, 0, 0]], "material": "white"})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].vertices.size(), 6u);
  expectNear(s.polygons[0].normal(), Vec3(0, 0, 1));
  EXPECT_NEAR(s.polygons[0].area(), 3.0, 1e-6);
}

TEST(SceneLoader, InstancedMeshIsStoredOnce) {
  const std::string json = sceneWith(R"({"type": "mesh", "file": "tetrahedron.obj", "material": "white"},
{"type": "mesh", "file": "tetrahedron.obj", "material": "red", "transform": {"translate": [5, 0, 0]}},
{"type": "group", "transform": {"translate": [0, 5, 0]}, "children": [
  {"type": "mesh", "file": "./tetrahedron.obj", "material": "white", "name": "third"}]})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.meshInstances.size(), 3u);
  for (const MeshInstance& mi : s.meshInstances) EXPECT_EQ(mi.mesh, 0u);
  // Shared meshes stay in object space; each instance carries its transform.
  EXPECT_EQ(s.meshes[0].bounds().lower, Vec3(0));
  EXPECT_EQ(s.meshes[0].bounds().upper, Vec3(1));
  EXPECT_TRUE(s.meshInstances[0].worldFromObject.isIdentity());
  expectNear(s.meshInstances[1].worldFromObject.point(Vec3(0)), Vec3(5, 0, 0));
  expectNear(s.meshInstances[2].worldFromObject.point(Vec3(0)), Vec3(0, 5, 0));
  EXPECT_EQ(s.meshInstances[1].material, 1u);
  EXPECT_EQ(s.meshInstances[2].name, "third");
  EXPECT_EQ(s.meshes[0].name, "tetrahedron.obj");
  EXPECT_EQ(s.uniqueTriangleCount(), 4u);
  EXPECT_EQ(s.instancedTriangleCount(), 12u);
  EXPECT_GT(s.meshes[0].positions.capacity(), s.meshes[0].positions.size());  // padded for Embree
}

TEST(SceneLoader, MeshUsedOnceHasItsTransformBakedIn) {
  const std::string json = sceneWith(
      R"({"type": "mesh", "file": "tetrahedron.obj", "material": "white", "transform": {"translate": [5, 0, 0], "scale": 2}})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.meshInstances.size(), 1u);
  EXPECT_TRUE(s.meshInstances[0].worldFromObject.isIdentity());
  expectNear(s.meshes[0].bounds().lower, Vec3(5, 0, 0));
  expectNear(s.meshes[0].bounds().upper, Vec3(7, 2, 2));
  EXPECT_GT(s.meshes[0].positions.capacity(), s.meshes[0].positions.size());
}

TEST(SceneLoader, SameFileWithAnotherSmoothFlagIsAnotherMesh) {
  const std::string json = sceneWith(R"({"type": "mesh", "file": "tetrahedron.obj", "material": "white"},
{"type": "mesh", "file": "tetrahedron.obj", "material": "white", "smooth": true},
{"type": "mesh", "file": "tetrahedron.obj", "material": "white", "smooth": true})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_FALSE(s.meshes[0].smoothShading);
  EXPECT_TRUE(s.meshes[1].smoothShading);
  EXPECT_EQ(s.meshes[1].normals.size(), s.meshes[1].vertexCount());
  EXPECT_EQ(s.meshInstances.size(), 3u);
}

TEST(SceneLoader, MeshFileMaterialsMatchSceneMaterialsByName) {
  const std::string json = "{\"format\": \"penumbra/1\", \"camera\": {\"eye\": [278, 273, -800], \"look_at\": [278, "
                           "273, 0]},\n\"materials\": {\"white\": {\"diffuse\": 0.7}, \"red\": {\"diffuse\": [0.6, 0.1, "
                           "0.1]}, \"grey\": {\"diffuse\": 0.3}, \"lamp\": {\"emission\": 5}},\n\"objects\": [\n"
                           "{\"type\": \"mesh\", \"file\": \"" PENUMBRA_MODELS_DIR "/cornell_box.obj\", "
                           "\"material\": \"grey\"},\n"
                           "{\"type\": \"mesh\", \"file\": \"" PENUMBRA_MODELS_DIR "/cornell_box.obj\", "
                           "\"material\": \"lamp\"}]}";
  Diagnostics d;
  const Scene s = load(json, d);
  // white and red faces take the scene's materials; green and light fall
  // back to each object's own, so the two objects need two copies.
  ASSERT_EQ(s.meshes.size(), 2u);
  for (std::uint32_t m = 0; m < 2; ++m) {
    const std::vector<std::uint32_t>& f = s.meshes[m].faceMaterials;
    ASSERT_EQ(f.size(), 36u);
    EXPECT_EQ(std::count(f.begin(), f.end(), 0u), 30);
    EXPECT_EQ(std::count(f.begin(), f.end(), 1u), 2);
    EXPECT_EQ(std::count(f.begin(), f.end(), m == 0 ? 2u : 3u), 4);
  }
  EXPECT_EQ(d.count("missing-material-library"), 1u);  // imported once for both
  EXPECT_EQ(d.count("unused-material"), 0u);
}

TEST(SceneLoader, CornellBoxObjFromSharedData) {
  const std::string json = "{\"format\": \"penumbra/1\", \"camera\": {\"eye\": [278, 273, -800], \"look_at\": [278, "
                           "273, 0]},\n\"materials\": {\"white\": {\"diffuse\": 0.73}, \"red\": {\"diffuse\": 0.5}, "
                           "\"green\": {\"diffuse\": 0.5}, \"light\": {\"emission\": [17, 12, 4]}},\n\"objects\": [\n"
                           "{\"type\": \"mesh\", \"file\": \"" PENUMBRA_MODELS_DIR "/cornell_box.obj\", "
                           "\"material\": \"white\"}]}";
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].triangleCount(), 36u);
  EXPECT_EQ(s.meshes[0].faceMaterials.size(), 36u);
  EXPECT_EQ(std::count(s.meshes[0].faceMaterials.begin(), s.meshes[0].faceMaterials.end(), 3u), 2);
  EXPECT_TRUE(s.hasEmitters());
  EXPECT_LE(d.total(), 1u);  // at most the missing .mtl
}

TEST(SceneLoader, EnergyGainIsAWarningNotAnError) {
  const std::string json = R"({"format": "penumbra/1", "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
"materials": {"shiny": {"diffuse": [0.6, 0.2, 0.2], "mirror": [0.6, 0.2, 0.2]}},
"objects": [{"type": "sphere", "material": "shiny"}]})";
  Diagnostics d;
  const Scene s = load(json, d);
  EXPECT_EQ(s.materials.size(), 1u);
  ASSERT_EQ(d.count("energy-gain"), 1u);
  EXPECT_NE(d.summary().front().find("\"shiny\""), std::string::npos);
  EXPECT_NE(d.summary().front().find("energy gain"), std::string::npos);
}

TEST(SceneLoader, ZeroAreaPolygonIsDroppedWithAWarning) {
  const std::string json = sceneWith(R"({"type": "quad", "name": "sliver", "vertices": [[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]], "material": "white"},
{"type": "quad", "vertices": )" + kUnitQuad + R"(, "material": "white"})");
  Diagnostics d;
  const Scene s = load(json, d);
  EXPECT_EQ(s.polygons.size(), 1u);
  ASSERT_EQ(d.count("zero-area-polygon"), 1u);
  const std::string first = d.summary().front();
  EXPECT_NE(first.find("dropped quad \"sliver\""), std::string::npos) << first;
  EXPECT_NE(first.find("inline.json:6:1"), std::string::npos) << first;  // sceneWith's objects start on line 6
}

TEST(SceneLoader, CoincidentVerticesAreStillAZeroAreaWarningNotABowTie) {
  // Folded back on one diagonal: no edges cross, there is just no area.
  const std::string json = sceneWith(R"({"type": "quad", "name": "folded", "vertices": [[0, 0, 0], [1, 1, 0], [1, 1, 0], [0, 0, 0]], "material": "white"},
{"type": "quad", "vertices": )" + kUnitQuad + R"(, "material": "white"})");
  Diagnostics d;
  const Scene s = load(json, d);
  EXPECT_EQ(s.polygons.size(), 1u);
  ASSERT_EQ(d.count("zero-area-polygon"), 1u);
  EXPECT_NE(d.summary().front().find("dropped quad \"folded\""), std::string::npos) << d.summary().front();
}

TEST(SceneLoader, NonPlanarQuadIsSplitIntoPlanarTriangles) {
  // The third corner is lifted to z = 0.5: the plane of the first three has
  // normal (0, -0.5, 1) / 1.118, and the fourth corner (0, 1, 0) lies
  // 0.5 / 1.118 = 0.447 off it.
  const std::string json = sceneWith(
      R"({"type": "quad", "name": "warped", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0.5], [0, 1, 0]], "material": "white"})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.polygons.size(), 2u);
  for (const Polygon& p : s.polygons) {
    EXPECT_EQ(p.vertices.size(), 3u);
    EXPECT_EQ(p.name, "warped");
    EXPECT_GT(p.normal().z, 0.0f);
  }
  // Split along 0-2: 2 x sqrt(1.25) / 2 = 1.118; along 1-3: 0.5 + sqrt(1.5) / 2 = 1.112.
  EXPECT_NEAR(s.polygons[0].area() + s.polygons[1].area(), 1.115, 0.004);
  ASSERT_EQ(d.count("non-planar-polygon"), 1u);
  const std::string first = d.summary().front();
  EXPECT_NE(first.find("quad \"warped\" is non-planar by 0.447"), std::string::npos) << first;
  EXPECT_NE(first.find("split into 2 planar triangles"), std::string::npos) << first;
}

TEST(SceneLoader, ZeroAreaMeshTrianglesAreCounted) {
  const std::string json = sceneWith(R"({"type": "mesh", "file": "degenerate.ply", "material": "white"})");
  Diagnostics d;
  const Scene s = load(json, d);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].triangleCount(), 2u);
  ASSERT_EQ(d.count("zero-area-triangles"), 1u);
  EXPECT_NE(d.summary().front().find("dropped 2 zero-area triangles from degenerate.ply"), std::string::npos)
      << d.summary().front();
}

TEST(SceneLoader, UnusedMaterialIsAWarning) {
  const std::string json = sceneWith(R"({"type": "sphere", "material": "white"})");
  Diagnostics d;
  load(json, d);
  EXPECT_EQ(d.count("unused-material"), 2u);  // red and lamp
  EXPECT_EQ(d.count("no-light"), 1u);         // lamp is the only emitter, and unused
}

TEST(SceneLoader, EmitterFacingAwayFromEverythingIsAWarning) {
  // A lamp above a floor, but wound to face up (+y) where there is nothing.
  const std::string json = sceneWith(R"({"type": "quad", "vertices": [[-5, 0, -5], [-5, 0, 5], [5, 0, 5], [5, 0, -5]], "material": "white"},
{"type": "quad", "name": "upside-down lamp", "vertices": [[0, 3, 0], [0, 3, 1], [1, 3, 1], [1, 3, 0]], "material": "lamp"})");
  Diagnostics d;
  load(json, d);
  ASSERT_EQ(d.count("emitter-faces-nothing"), 1u);
  bool found = false;
  for (const std::string& line : d.summary()) found = found || line.find("\"upside-down lamp\"") != std::string::npos;
  EXPECT_TRUE(found);
}

std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(SceneLoader, CornellBoxLoadsWithoutAWarning) {
  Diagnostics d;
  const Result<Scene> r = loadScene(PENUMBRA_SOURCE_DIR "/scenes/cornell-box.json", d);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Scene& s = r.value();
  // 16 quads (floor, ceiling, back, two walls, light, 2 x 5 block faces);
  // the non-planar red wall becomes two triangles, as its "non_planar" key says.
  EXPECT_EQ(s.polygons.size(), 17u);
  EXPECT_EQ(s.materialNames, (std::vector<std::string>{"white", "red", "green", "light"}));
  EXPECT_EQ(s.materials[3].emission, Rgb(17, 12, 4));
  EXPECT_EQ(s.camera.width, 512);
  EXPECT_EQ(s.render.spp, 16);
  EXPECT_EQ(s.render.maxDepth, 8);
  EXPECT_EQ(d.total(), 0u) << (d.summary().empty() ? "" : d.summary().front());
}

TEST(SceneLoader, CornellRedWallWithoutTheKeyWarnsAndSplitsTheSame) {
  // The published coordinates with and without "non_planar": "split": the
  // same triangles in the same order, bit for bit; only the warning differs.
  const std::filesystem::path file = PENUMBRA_SOURCE_DIR "/scenes/cornell-box.json";
  const std::string shipped = readText(file);
  const std::string key = ", \"non_planar\": \"split\"";
  ASSERT_NE(shipped.find(key), std::string::npos) << "the red wall should state its split";
  std::string unstated = shipped;
  unstated.erase(unstated.find(key), key.size());
  ASSERT_EQ(unstated.find("non_planar"), std::string::npos);

  Diagnostics quiet, warned;
  const Result<Scene> stated = parseScene(shipped, file, quiet);
  const Result<Scene> plain = parseScene(unstated, file, warned);
  ASSERT_TRUE(stated.ok() && plain.ok());
  EXPECT_EQ(quiet.total(), 0u);
  EXPECT_EQ(warned.total(), 1u);
  ASSERT_EQ(warned.count("non-planar-polygon"), 1u);
  const std::string warning = warned.summary().front();
  EXPECT_NE(warning.find("\"red_wall\""), std::string::npos) << warning;
  EXPECT_NE(warning.find("non-planar by 3.2"), std::string::npos) << warning;
  EXPECT_NE(warning.find("split into 2 planar triangles"), std::string::npos) << warning;

  ASSERT_EQ(stated->polygons.size(), plain->polygons.size());
  for (std::size_t i = 0; i < plain->polygons.size(); ++i) {
    const Polygon &a = stated->polygons[i], &b = plain->polygons[i];
    EXPECT_EQ(a.name, b.name) << i;
    EXPECT_EQ(a.material, b.material) << i;
    ASSERT_EQ(a.vertices.size(), b.vertices.size()) << i;
    for (std::size_t v = 0; v < a.vertices.size(); ++v) EXPECT_EQ(a.vertices[v], b.vertices[v]) << i << " " << v;
  }
  EXPECT_EQ(stated->polygons[4].name, "red_wall");
  EXPECT_EQ(stated->polygons[5].name, "red_wall");
  EXPECT_EQ(stated->polygons[4].vertices.size(), 3u);
}

TEST(SceneLoader, NonPlanarSplitOnAPlanarQuadChangesNothing) {
  Diagnostics d;
  const Scene s = load(
      sceneWith(R"({"type": "quad", "non_planar": "split", "vertices": )" + kUnitQuad + R"(, "material": "white"})"), d);
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].vertices.size(), 4u);
  EXPECT_EQ(d.count("non-planar-polygon"), 0u);
}

TEST(SceneLoader, CornellBoxShowsRedOnTheLeftGreenOnTheRight) {
  Diagnostics d;
  const Result<Scene> r = loadScene(PENUMBRA_SOURCE_DIR "/scenes/cornell-box.json", d);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Scene& s = r.value();
  const CameraFrame frame(s.camera);
  Vec3 red(0.0f), green(0.0f);
  int redCount = 0, greenCount = 0;
  for (const Polygon& p : s.polygons)
    for (const Vec3& v : p.vertices) {
      if (s.materialNames[p.material] == "red") red += v, ++redCount;
      if (s.materialNames[p.material] == "green") green += v, ++greenCount;
    }
  ASSERT_GT(redCount, 0);
  ASSERT_GT(greenCount, 0);
  // Image x grows along the camera's right vector.
  EXPECT_LT(glm::dot(red / float(redCount) - frame.eye, frame.right), 0.0f);
  EXPECT_GT(glm::dot(green / float(greenCount) - frame.eye, frame.right), 0.0f);
  // Every wall faces into the box, towards its centre.
  const Vec3 centre(278, 274, 280);
  for (const Polygon& p : s.polygons) {
    if (p.name != "light" && p.name.rfind("short_block", 0) != 0 && p.name.rfind("tall_block", 0) != 0) {
      EXPECT_GT(glm::dot(centre - p.vertices[0], p.normal()), 0.0f) << p.name;
    }
  }
  // The light faces down.
  for (const Polygon& p : s.polygons) {
    if (p.name == "light") {
      EXPECT_LT(p.normal().y, -0.99f);
    }
  }
}

TEST(SceneLoader, ShippedScenesLoad) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(PENUMBRA_SOURCE_DIR "/scenes")) {
    const std::filesystem::path& p = entry.path();
    if (p.extension() != ".json" || p.filename().string().find(".schema.") != std::string::npos) continue;
    Diagnostics d;
    const Result<Scene> r = loadScene(p, d);
    EXPECT_TRUE(r.ok()) << p << ": " << (r.ok() ? "" : r.error().message);
    ++count;
  }
  EXPECT_GE(count, 1);
}

// The schema is documentation (no validator library is available to run it);
// these keep it in step with what the loader accepts, read from the loader's
// own tables (engine/scene_loader_keys.h, engine/setting_names.h).
std::set<std::string> keysOf(const nlohmann::json& object) {
  std::set<std::string> keys;
  if (!object.is_object() || !object.contains("properties")) return keys;
  for (const auto& [k, v] : object["properties"].items()) keys.insert(k);
  return keys;
}

std::set<std::string> asSet(scene_detail::keys::KeyList keys) { return {keys.begin(), keys.end()}; }

nlohmann::json readSchema() {
  std::ifstream in(PENUMBRA_SOURCE_DIR "/scenes/penumbra.schema.json");
  EXPECT_TRUE(in.good());
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json::object();
}

TEST(SceneLoader, SchemaListsTheLoadersKeys) {
  namespace keys = scene_detail::keys;
  const nlohmann::json schema = readSchema();
  EXPECT_EQ(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(keysOf(schema), asSet(keys::kScene));
  const nlohmann::json& defs = schema["$defs"];
  EXPECT_EQ(keysOf(defs["camera"]), asSet(keys::kCamera));
  EXPECT_EQ(keysOf(defs["render"]), asSet(keys::kRender));
  EXPECT_EQ(keysOf(defs["render"]["properties"]["filter"]), asSet(keys::kFilter));
  EXPECT_EQ(keysOf(defs["radiosity"]), asSet(keys::kRadiosity));
  EXPECT_EQ(keysOf(defs["material"]), asSet(keys::kMaterial));
  EXPECT_EQ(keysOf(defs["transform"]), asSet(keys::kTransform));
  for (const keys::ObjectKind& kind : keys::kObjectKinds)
    EXPECT_EQ(keysOf(defs.value(std::string(kind.type), nlohmann::json::object())), asSet(kind.keys)) << kind.type;
  std::set<std::string> objectTypes, operandTypes;
  for (const auto& type : defs["object"]["properties"]["type"]["enum"]) objectTypes.insert(type.get<std::string>());
  for (const auto& operand : defs["csg"]["properties"]["children"]["items"]["anyOf"])
    operandTypes.insert(operand["$ref"].get<std::string>().substr(std::string("#/$defs/").size()));
  EXPECT_EQ(objectTypes, asSet(keys::kObjectTypes));
  EXPECT_EQ(operandTypes, asSet(keys::kCsgOperandTypes));
}

// docs/scene-format.md is the users' reference: every key the loader accepts
// is written there (as `key` in the prose and tables, or "key" in an example),
// so a key added to a table cannot go undocumented.
TEST(SceneLoader, SceneFormatDocumentsTheLoadersKeys) {
  namespace keys = scene_detail::keys;
  std::ifstream in(PENUMBRA_SOURCE_DIR "/docs/scene-format.md");
  ASSERT_TRUE(in.good());
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::set<std::string> accepted;
  for (keys::KeyList list : {keys::KeyList(keys::kScene), keys::KeyList(keys::kCamera), keys::KeyList(keys::kRender),
                             keys::KeyList(keys::kFilter), keys::KeyList(keys::kRadiosity),
                             keys::KeyList(keys::kMaterial), keys::KeyList(keys::kTransform),
                             keys::KeyList(keys::kObjectTypes)})
    accepted.insert(list.begin(), list.end());
  for (const keys::ObjectKind& kind : keys::kObjectKinds) accepted.insert(kind.keys.begin(), kind.keys.end());
  for (const std::string& key : accepted)
    EXPECT_TRUE(docs.find("`" + key + "`") != std::string::npos || docs.find('"' + key + '"') != std::string::npos)
        << key << " is accepted but not in docs/scene-format.md";
}

/// The schema's enum and default of a setting against its name table; no
/// default where the setting's depends on others.
template <class Enum>
void expectSchemaNames(const nlohmann::json& property, std::optional<Enum> defaultValue) {
  std::vector<std::string> listed;
  for (const auto& name : property["enum"]) listed.push_back(name.get<std::string>());
  const auto names = settingNames<Enum>();
  EXPECT_EQ(listed, std::vector<std::string>(names.begin(), names.end()));
  if (defaultValue)
    EXPECT_EQ(property["default"], std::string(settingName(*defaultValue)));
  else
    EXPECT_FALSE(property.contains("default"));
}

TEST(SceneLoader, SchemaNamesTheSettingsChoices) {
  const nlohmann::json schema = readSchema();
  const nlohmann::json& render = schema["$defs"]["render"]["properties"];
  const nlohmann::json& radiosity = schema["$defs"]["radiosity"]["properties"];
  expectSchemaNames(render["filter"]["properties"]["type"], std::optional(RenderSettings{}.filter));
  expectSchemaNames(render["tone_map"], std::optional(RenderSettings{}.toneMap));
  expectSchemaNames(render["fresnel"], std::optional(RenderSettings{}.fresnel));
  // The sampler's default depends on the integrator (samplerOf): the schema names none.
  expectSchemaNames(render["sampler"], RenderSettings{}.sampler);
  expectSchemaNames(radiosity["form_factors"], std::optional(RadiositySettings{}.formFactors));
  expectSchemaNames(radiosity["solver"], std::optional(RadiositySettings{}.solver));
}

}  // namespace
}  // namespace penumbra
