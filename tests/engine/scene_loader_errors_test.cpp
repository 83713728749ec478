// Every way a scene file can be wrong: each case checks that loading fails at
// the offending value's line and column (counted in the test's own text) and
// that the message says what is wrong and how to fix it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "engine/input_file.h"

#include "engine/scene_loader_test_util.h"

namespace penumbra {
namespace {

using test::expectErrorAt;
using test::sceneWith;

const std::string kSphere = R"({"type": "sphere", "radius": 1, "material": "white"})";

std::string withCamera(const std::string& camera) {
  return "{\"format\": \"penumbra/1\",\n\"camera\": " + camera + "\n}";
}

TEST(SceneLoaderErrors, MalformedJson) {
  const std::string json = "{\"format\": \"penumbra/1\",\n\"camera\": {\"eye\": [0, 0, 5] \"look_at\": [0, 0, 0]}}";
  expectErrorAt(json, "\"look_at\"", {"expected ',' or '}' after an object member"});
}

TEST(SceneLoaderErrors, DuplicateKey) {
  const std::string json = sceneWith(kSphere, R"("render": {"spp": 4, "spp": 8})");
  expectErrorAt(json, "\"spp\": 8", {"duplicate key \"spp\""});
}

TEST(SceneLoaderErrors, MissingFormat) {
  const std::string json = "{\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]}}";
  expectErrorAt(json, "{", {"no \"format\"", "penumbra/1"});
}

TEST(SceneLoaderErrors, UnsupportedFormatVersion) {
  const std::string json = "{\"format\": \"penumbra/2\", \"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]}}";
  expectErrorAt(json, "\"penumbra/2\"", {"unsupported format \"penumbra/2\"", "reads \"penumbra/1\" only"});
}

TEST(SceneLoaderErrors, UnknownTopLevelKey) {
  const std::string json = sceneWith(kSphere, R"("objets": [])");
  expectErrorAt(json, "\"objets\"", {"unknown key \"objets\"", "did you mean \"objects\"?"});
}

TEST(SceneLoaderErrors, UnknownCameraKey) {
  const std::string json = withCamera(R"({"eye": [0, 0, 5], "look_at": [0, 0, 0], "fovy": 40})");
  expectErrorAt(json, "\"fovy\"", {"unknown key \"fovy\" in camera", "did you mean \"fov_y\"?"});
}

TEST(SceneLoaderErrors, UnknownRenderKey) {
  const std::string json = sceneWith(kSphere, R"("render": {"max_dept": 3})");
  expectErrorAt(json, "\"max_dept\"", {"unknown key \"max_dept\" in render", "did you mean \"max_depth\"?"});
}

TEST(SceneLoaderErrors, UnknownFilterKeyListsTheKnownOnes) {
  const std::string json = sceneWith(kSphere, R"("render": {"filter": {"type": "box", "width": 2}})");
  expectErrorAt(json, "\"width\"", {"unknown key \"width\" in render.filter", "filter takes these keys: type, radius"});
}

TEST(SceneLoaderErrors, UnknownRadiosityKey) {
  const std::string json = sceneWith(kSphere, R"("radiosity": {"tolerence": 0.001})");
  expectErrorAt(json, "\"tolerence\"", {"unknown key \"tolerence\"", "did you mean \"tolerance\"?"});
}

TEST(SceneLoaderErrors, UnknownMaterialKey) {
  const std::string json = "{\"format\": \"penumbra/1\",\n\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},\n"
                           "\"materials\": {\"white\": {\"difuse\": [0.5, 0.5, 0.5]}}}";
  expectErrorAt(json, "\"difuse\"", {"unknown key \"difuse\" in materials.white", "did you mean \"diffuse\"?"});
}

TEST(SceneLoaderErrors, UnknownObjectKey) {
  const std::string json = sceneWith(R"({"type": "sphere", "radious": 2, "material": "white"})");
  expectErrorAt(json, "\"radious\"", {"unknown key \"radious\" in objects[0]", "did you mean \"radius\"?"});
}

TEST(SceneLoaderErrors, UnknownKeyInANestedGroupChild) {
  const std::string json = sceneWith(
      R"({"type": "group", "children": [{"type": "group", "children": [{"type": "box", "mx": [1, 1, 1], "material": "white"}]}]})");
  expectErrorAt(json, "\"mx\"", {"unknown key \"mx\" in objects[0].children[0].children[0]", "did you mean \"max\"?"});
}

TEST(SceneLoaderErrors, UnknownTransformKey) {
  const std::string json =
      sceneWith(R"({"type": "sphere", "material": "white", "transform": {"translation": [1, 0, 0]}})");
  expectErrorAt(json, "\"translation\"", {"unknown key \"translation\"", "did you mean \"translate\"?"});
}

TEST(SceneLoaderErrors, UnknownLightKey) {
  const std::string json =
      sceneWith(kSphere, R"("lights": [{"type": "point", "positon": [0, 1, 0], "intensity": [1, 1, 1]}])");
  expectErrorAt(json, "\"positon\"", {"unknown key \"positon\" in lights[0]", "did you mean \"position\"?"});
}

TEST(SceneLoaderErrors, UnknownObjectType) {
  const std::string json = sceneWith(R"({"type": "sphear", "material": "white"})");
  expectErrorAt(json, "\"sphear\"", {"unknown value \"sphear\"", "did you mean \"sphere\"?"});
}

TEST(SceneLoaderErrors, WrongTypeForAPoint) {
  const std::string json = withCamera(R"({"eye": [0, 5], "look_at": [0, 0, 0]})");
  expectErrorAt(json, "[0, 5]", {"camera.eye", "expected an array of 3 numbers", "[0,5]"});
}

TEST(SceneLoaderErrors, WrongTypeForAnInteger) {
  const std::string json = sceneWith(kSphere, R"("render": {"spp": "many"})");
  expectErrorAt(json, "\"many\"", {"render.spp", "expected an integer", "\"many\""});
}

TEST(SceneLoaderErrors, FractionalInteger) {
  const std::string json = sceneWith(kSphere, R"("render": {"spp": 2.5})");
  expectErrorAt(json, "2.5", {"render.spp", "expected an integer"});
}

TEST(SceneLoaderErrors, WrongTypeForAMaterialName) {
  const std::string json = sceneWith(R"({"type": "sphere", "material": 3})");
  expectErrorAt(json, "3}", {"objects[0].material", "expected a string"});
}

TEST(SceneLoaderErrors, ReflectanceAboveOne) {
  const std::string json = "{\"format\": \"penumbra/1\",\n\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},\n"
                           "\"materials\": {\"hot\": {\"diffuse\": [0.5, 1.2, 0.5]}}}";
  expectErrorAt(json, "[0.5, 1.2", {"materials.hot.diffuse", "green", "outside [0, 1]"});
}

TEST(SceneLoaderErrors, NegativeReflectance) {
  const std::string json = "{\"format\": \"penumbra/1\",\n\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},\n"
                           "\"materials\": {\"odd\": {\"mirror\": [-0.1, 0, 0]}}}";
  expectErrorAt(json, "[-0.1", {"materials.odd.mirror", "red", "outside [0, 1]"});
}

TEST(SceneLoaderErrors, NegativeEmission) {
  const std::string json = "{\"format\": \"penumbra/1\",\n\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},\n"
                           "\"materials\": {\"sink\": {\"emission\": [1, -1, 1]}}}";
  expectErrorAt(json, "[1, -1", {"emission", "negative"});
}

TEST(SceneLoaderErrors, NumberOverflowingToInfinity) {
  const std::string json = sceneWith(R"({"type": "sphere", "radius": 1e999, "material": "white"})");
  expectErrorAt(json, "1e999", {"1e999", "overflows to infinity"});
}

TEST(SceneLoaderErrors, NumberOverflowingSinglePrecision) {
  const std::string json = sceneWith(R"({"type": "sphere", "radius": 1e300, "material": "white"})");
  expectErrorAt(json, "1e300", {"objects[0].radius", "single precision"});
}

TEST(SceneLoaderErrors, NegativeRadius) {
  const std::string json = sceneWith(R"({"type": "sphere", "radius": -1, "material": "white"})");
  expectErrorAt(json, "-1", {"objects[0].radius", "is -1", "must be positive"});
}

TEST(SceneLoaderErrors, ZeroRadius) {
  const std::string json = sceneWith(R"({"type": "cylinder", "radius": 0, "material": "white"})");
  expectErrorAt(json, "0,", {"objects[0].radius", "is 0", "must be positive"}, "\"radius\"");
}

TEST(SceneLoaderErrors, NegativeConeRadius) {
  const std::string json = sceneWith(R"({"type": "cone", "top_radius": -0.5, "material": "white"})");
  expectErrorAt(json, "-0.5", {"top_radius", "at least 0"});
}

TEST(SceneLoaderErrors, MissingMeshFileNamesTheResolvedPath) {
  const std::string json = sceneWith(R"({"type": "mesh", "file": "models/missing.ply", "material": "white"})");
  expectErrorAt(json, "\"models/missing.ply\"", {"not found", test::kDataDir + "models/missing.ply"});
}

TEST(SceneLoaderErrors, MeshWithOutOfRangeIndices) {
  const std::string json = sceneWith(R"({"type": "mesh", "file": "bad_index.ply", "material": "white"})");
  expectErrorAt(json, "\"bad_index.ply\"", {"mesh file bad_index.ply", "face 1", "vertex 7"});
}

TEST(SceneLoaderErrors, CameraEyeEqualsLookAt) {
  const std::string json = withCamera(R"({"eye": [1, 2, 3], "look_at": [1, 2, 3]})");
  expectErrorAt(json, "[1, 2, 3]}", {"camera.look_at", "equals eye", "no viewing direction"});
}

TEST(SceneLoaderErrors, CameraUpParallelToView) {
  const std::string json = withCamera(R"({"eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 0, 2]})");
  expectErrorAt(json, "[0, 0, 2]", {"camera.up", "parallel to the viewing direction"});
}

TEST(SceneLoaderErrors, CameraLookingStraightDownNeedsAnUp) {
  const std::string json = withCamera(R"({"eye": [0, 5, 0], "look_at": [0, 0, 0]})");
  expectErrorAt(json, "{\"eye\"", {"default up", "parallel", "give \"up\""});
}

TEST(SceneLoaderErrors, FieldOfViewZero) {
  const std::string json = withCamera(R"({"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 0})");
  expectErrorAt(json, "0}", {"camera.fov_y", "outside (0, 180)"}, "fov_y");
}

TEST(SceneLoaderErrors, FieldOfViewOf180Degrees) {
  const std::string json = withCamera(R"({"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 180})");
  expectErrorAt(json, "180", {"camera.fov_y", "180 degrees", "outside (0, 180)"});
}

TEST(SceneLoaderErrors, ResolutionNotPositive) {
  const std::string json = withCamera(R"({"eye": [0, 0, 5], "look_at": [0, 0, 0], "resolution": [0, 100]})");
  expectErrorAt(json, "0, 100", {"camera.resolution[0]", "out of range"});
}

TEST(SceneLoaderErrors, ResolutionTooLarge) {
  const std::string json =
      withCamera(R"({"eye": [0, 0, 5], "look_at": [0, 0, 0], "resolution": [100000, 100000]})");
  expectErrorAt(json, "[100000", {"camera.resolution", "10000000000 pixels", "2^31"});
}

TEST(SceneLoaderErrors, IndexOfRefractionNotPositive) {
  const std::string json = "{\"format\": \"penumbra/1\",\n\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},\n"
                           "\"materials\": {\"glass\": {\"transmission\": [1, 1, 1], \"ior\": 0}}}";
  expectErrorAt(json, "0}", {"materials.glass.ior", "must be positive"}, "\"ior\"");
}

TEST(SceneLoaderErrors, UndefinedMaterialSuggestsTheNearest) {
  const std::string json = sceneWith(R"({"type": "sphere", "material": "whte"})");
  expectErrorAt(json, "\"whte\"", {"material \"whte\" is not defined", "did you mean \"white\"?"});
}

TEST(SceneLoaderErrors, UndefinedMaterialListsTheDefinedOnes) {
  const std::string json = sceneWith(R"({"type": "sphere", "material": "velvet"})");
  expectErrorAt(json, "\"velvet\"", {"material \"velvet\" is not defined", "white, red, lamp"});
}

TEST(SceneLoaderErrors, LeafWithoutMaterial) {
  const std::string json = sceneWith(R"({"type": "sphere", "radius": 2})");
  expectErrorAt(json, "{\"type\": \"sphere\"", {"objects[0]", "has no \"material\"", "enclosing group"});
}

TEST(SceneLoaderErrors, ZeroScaleIsDegenerate) {
  const std::string json =
      sceneWith(R"({"type": "sphere", "material": "white", "transform": {"scale": [1, 0, 1]}})");
  expectErrorAt(json, "[1, 0, 1]", {"transform.scale", "degenerate", "non-zero scale"});
}

TEST(SceneLoaderErrors, SingularMatrixIsDegenerate) {
  const std::string json = sceneWith(
      R"({"type": "box", "material": "white", "transform": {"matrix": [[1, 0, 0, 0], [2, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}})");
  expectErrorAt(json, "[[1, 0", {"transform.matrix", "degenerate"});
}

TEST(SceneLoaderErrors, GroupScalesMultiplyingToNothing) {
  const std::string json = sceneWith(
      R"({"type": "group", "transform": {"scale": 1e-10}, "children": [{"type": "sphere", "material": "white", "transform": {"scale": 1e-10}}]})");
  // Each scale alone is fine for a float; their product is not (its cube underflows).
  expectErrorAt(json, "{\"scale\": 1e-10}}", {"children[0].transform", "enclosing groups", "degenerate"},
                "\"children\"");
}

TEST(SceneLoaderErrors, NonAffineMatrix) {
  const std::string json = sceneWith(
      R"({"type": "box", "material": "white", "transform": {"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]}})");
  expectErrorAt(json, "[0, 0, 1, 1]", {"transform.matrix[3]", "not affine", "[0, 0, 0, 1]"});
}

TEST(SceneLoaderErrors, MatrixCombinedWithTranslate) {
  const std::string json = sceneWith(
      R"({"type": "box", "material": "white", "transform": {"translate": [1, 0, 0], "matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}})");
  expectErrorAt(json, "\"matrix\"", {"cannot be combined"});
}

TEST(SceneLoaderErrors, ZeroRotationAxis) {
  const std::string json = sceneWith(
      R"({"type": "box", "material": "white", "transform": {"rotate": {"axis": [0, 0, 0], "degrees": 10}}})");
  expectErrorAt(json, "[0, 0, 0]", {"transform.rotate.axis", "zero vector"}, "\"axis\"");
}

TEST(SceneLoaderErrors, BoxMinNotBelowMax) {
  const std::string json = sceneWith(R"({"type": "box", "min": [0, 0, 0], "max": [1, 0, 1], "material": "white"})");
  expectErrorAt(json, "[1, 0, 1]", {"objects[0].max", "not above min", "along y"});
}

TEST(SceneLoaderErrors, CylinderBaseEqualsTop) {
  const std::string json =
      sceneWith(R"({"type": "cylinder", "base": [1, 1, 1], "top": [1, 1, 1], "radius": 1, "material": "white"})");
  expectErrorAt(json, "[1, 1, 1], \"radius\"", {"objects[0].top", "equals its base", "no axis"});
}

TEST(SceneLoaderErrors, ConeBaseEqualsTop) {
  const std::string json = sceneWith(R"({"type": "cone", "base": [0, 1, 0], "material": "white"})");
  // The default top is [0, 1, 0] as well.
  expectErrorAt(json, "{\"type\": \"cone\"", {"objects[0]", "equals its base"});
}

TEST(SceneLoaderErrors, PlaneWithZeroNormal) {
  const std::string json = sceneWith(R"({"type": "plane", "normal": [0, 0, 0], "material": "white"})");
  expectErrorAt(json, "[0, 0, 0]", {"objects[0].normal", "zero vector"}, "\"normal\"");
}

TEST(SceneLoaderErrors, CsgDifferenceOfOneChild) {
  const std::string json =
      sceneWith(R"({"type": "csg", "op": "difference", "children": [{"type": "box", "material": "white"}]})");
  expectErrorAt(json, "[{\"type\": \"box\"", {"objects[0].children", "at least two children"});
}

TEST(SceneLoaderErrors, QuadWithThreeVertices) {
  const std::string json = sceneWith(R"({"type": "quad", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0]], "material": "white"})");
  expectErrorAt(json, "[[0, 0, 0]", {"objects[0].vertices", "at least 4"});
}

TEST(SceneLoaderErrors, QuadWithFiveVertices) {
  const std::string json = sceneWith(
      R"({"type": "quad", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0.5, 0]], "material": "white"})");
  expectErrorAt(json, "[[0, 0, 0]", {"exactly 4 vertices", "polygon"});
}

TEST(SceneLoaderErrors, SelfIntersectingPolygon) {
  const std::string json = sceneWith(
      R"({"type": "polygon", "vertices": [[0, 0, 0], [2, 2, 0], [2, 0, 0], [0, 1, 0]], "material": "white"})");
  expectErrorAt(json, "{\"type\": \"polygon\"", {"edges cross each other", "in order around the boundary"});
}

TEST(SceneLoaderErrors, BowTieQuadSaysItsEdgesCross) {
  // The halves cancel, so the net area is zero; it is still an input error,
  // not an empty quad to drop.
  const std::string json =
      sceneWith(R"({"type": "quad", "vertices": [[0, 0, 0], [1, 1, 0], [1, 0, 0], [0, 1, 0]], "material": "white"})");
  expectErrorAt(json, "{\"type\": \"quad\"",
                {"objects[0]", "the quad's edges cross each other",
                 "the edge from vertex 0 to 1 crosses the edge from vertex 2 to 3", "bow-tie or figure-eight",
                 "in order around the boundary", "swap vertices 1 and 2"});
}

TEST(SceneLoaderErrors, BowTieUnderAMirrorIsNumberedAsInTheFile) {
  // The mirror reverses the list inside the loader; the message must not.
  const std::string json = sceneWith(
      R"({"type": "group", "transform": {"scale": [-1, 1, 1]}, "children": [
{"type": "quad", "vertices": [[0, 0, 0], [1, 1, 0], [1, 0, 0], [0, 1, 0]], "material": "white"}]})");
  expectErrorAt(json, "{\"type\": \"quad\"", {"objects[0].children[0]", "edges cross each other", "swap vertices 1 and 2"});
}

TEST(SceneLoaderErrors, NonPlanarTakesOnlySplit) {
  const std::string json = sceneWith(
      R"({"type": "quad", "non_planar": "keep", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0.5], [0, 1, 0]], "material": "white"})");
  expectErrorAt(json, "\"keep\"", {"objects[0].non_planar", "unknown value \"keep\"", "only accepted value is \"split\""});
  const std::string notAString = sceneWith(
      R"({"type": "polygon", "non_planar": true, "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0]], "material": "white"})");
  expectErrorAt(notAString, "true", {"objects[0].non_planar", "string"});
}

TEST(SceneLoaderErrors, SpotLightNeedsExactlyOneDirection) {
  const std::string json = sceneWith(
      kSphere, R"("lights": [{"type": "spot", "position": [0, 1, 0], "intensity": 1, "direction": [0, -1, 0], "look_at": [0, 0, 0]}])");
  expectErrorAt(json, "{\"type\": \"spot\"", {"lights[0]", "exactly one of \"look_at\"", "\"direction\""});
}

TEST(SceneLoaderErrors, SpotLightAngleOutOfRange) {
  const std::string json = sceneWith(
      kSphere, R"("lights": [{"type": "spot", "position": [0, 1, 0], "intensity": 1, "direction": [0, -1, 0], "angle": 120}])");
  expectErrorAt(json, "120", {"lights[0].angle", "outside (0, 90]", "half-angle"});
}

TEST(SceneLoaderErrors, SpotFalloffBeyondTheCone) {
  const std::string json = sceneWith(
      kSphere,
      R"("lights": [{"type": "spot", "position": [0, 1, 0], "intensity": 1, "direction": [0, -1, 0], "angle": 20, "falloff_start": 25}])");
  expectErrorAt(json, "25", {"lights[0].falloff_start", "outside [0, angle = 20]"});
}

TEST(SceneLoaderErrors, NegativeLightIntensity) {
  const std::string json =
      sceneWith(kSphere, R"("lights": [{"type": "point", "position": [0, 1, 0], "intensity": [1, -2, 1]}])");
  expectErrorAt(json, "[1, -2, 1]", {"lights[0].intensity", "negative"});
}

TEST(SceneLoaderErrors, DirectionalLightWithoutDirection) {
  const std::string json =
      sceneWith(kSphere, R"("lights": [{"type": "directional", "direction": [0, 0, 0], "irradiance": 1}])");
  expectErrorAt(json, "[0, 0, 0]", {"lights[0].direction", "zero vector"}, "\"direction\"");
}

TEST(SceneLoaderErrors, UnknownSolver) {
  const std::string json = sceneWith(kSphere, R"("radiosity": {"solver": "gauss_seidel"})");
  expectErrorAt(json, "\"gauss_seidel\"", {"radiosity.solver", "did you mean \"gauss-seidel\"?"});
}

TEST(SceneLoaderErrors, UnknownFormFactorMethodListsTheChoices) {
  const std::string json = sceneWith(kSphere, R"("radiosity": {"form_factors": "monte-carlo"})");
  expectErrorAt(json, "\"monte-carlo\"", {"radiosity.form_factors", "hemicube, raycast, analytic"});
}

TEST(SceneLoaderErrors, ToleranceOutOfRange) {
  const std::string json = sceneWith(kSphere, R"("radiosity": {"tolerance": 0})");
  expectErrorAt(json, "0}", {"radiosity.tolerance", "outside (0, 1)"}, "tolerance");
}

TEST(SceneLoaderErrors, NegativeElementArea) {
  const std::string json = sceneWith(kSphere, R"("radiosity": {"max_element_area": -5})");
  expectErrorAt(json, "-5", {"radiosity.max_element_area", "must not be negative"});
}

TEST(SceneLoaderErrors, ZeroIterations) {
  const std::string json = sceneWith(kSphere, R"("radiosity": {"max_iterations": 0})");
  expectErrorAt(json, "0}", {"radiosity.max_iterations", "out of range", "at least 1"}, "max_iterations");
}

TEST(SceneLoaderErrors, UnknownIntegrator) {
  const std::string json = sceneWith(kSphere, R"("render": {"integrator": "pathtracer"})");
  expectErrorAt(json, "\"pathtracer\"", {"render.integrator", "unknown value"});
}

TEST(SceneLoaderErrors, MissingTextureFile) {
  const std::string json = "{\"format\": \"penumbra/1\",\n\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},\n"
                           "\"materials\": {\"wood\": {\"texture\": \"wood.png\"}}}";
  expectErrorAt(json, "\"wood.png\"", {"materials.wood.texture", "texture wood.png", "no such file"});
}

TEST(SceneLoaderErrors, ObjectsMustBeAnArray) {
  const std::string json = sceneWith(kSphere, R"("lights": {"type": "point"})");
  expectErrorAt(json, "{\"type\": \"point\"}", {"lights", "expected an array"});
}

TEST(SceneLoaderErrors, CameraIsRequired) {
  const std::string json = "{\"format\": \"penumbra/1\", \"objects\": []}";
  expectErrorAt(json, "{", {"needs a \"camera\""});
}

TEST(SceneLoaderErrors, LoadSceneOfAMissingFileSaysSo) {
  Diagnostics d;
  const Result<Scene> r = loadScene(test::kDataDir + "no_such_scene.json", d);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no_such_scene.json"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("cannot open"), std::string::npos) << r.error().message;
}

std::string loadError(const std::filesystem::path& file) {
  Diagnostics d;
  const Result<Scene> r = loadScene(file, d);
  if (r.ok()) {
    ADD_FAILURE() << file << " loaded";
    return {};
  }
  return r.error().message;
}

// Reading /dev/zero never ends, and a FIFO blocks until a writer comes:
// neither is opened.
TEST(SceneLoaderErrors, DeviceAsTheSceneIsRefusedBeforeReading) {
  const std::string m = loadError("/dev/zero");
  EXPECT_NE(m.find("/dev/zero: the scene file is a character device"), std::string::npos) << m;
}

TEST(SceneLoaderErrors, FifoAsTheSceneIsRefusedBeforeReading) {
  const std::filesystem::path fifo =
      std::filesystem::temp_directory_path() / ("penumbra-scene-fifo-" + std::to_string(::getpid()));
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string m = loadError(fifo);
  std::filesystem::remove(fifo);
  EXPECT_NE(m.find("FIFO"), std::string::npos) << m;
}

TEST(SceneLoaderErrors, FolderAsTheSceneIsRefused) {
  const std::string m = loadError(test::kDataDir);
  EXPECT_NE(m.find("is a folder"), std::string::npos) << m;
}

// A sparse file: its size is over the limit, but nothing is written or read.
TEST(SceneLoaderErrors, SceneFileOverTheLimitIsRefusedBeforeReading) {
  const std::filesystem::path big =
      std::filesystem::temp_directory_path() / ("penumbra-scene-big-" + std::to_string(::getpid()) + ".json");
  { std::ofstream(big).put('{'); }
  std::filesystem::resize_file(big, kMaxSceneFileBytes + 1);
  const std::string m = loadError(big);
  std::filesystem::remove(big);
  EXPECT_NE(m.find("more than the 256.0 MiB it may be"), std::string::npos) << m;
  EXPECT_NE(m.find("own files"), std::string::npos) << m;
}

}  // namespace
}  // namespace penumbra
