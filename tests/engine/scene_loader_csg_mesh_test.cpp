// Closed triangle meshes as CSG leaves through the whole loader: the mesh is
// read from its file into the tree, in its own space under the leaf's
// transform; open or inconsistently wound meshes are refused at their "file"
// with the object and the file named; Scene::bounds() takes the tree's box.
#include <gtest/gtest.h>

#include "engine/scene_loader_test_util.h"

namespace penumbra::test {
namespace {

/// Shapes' boxes are padded by a few ulps against rounding.
void expectNearVec(const Vec3& a, const Vec3& b) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], 1e-4f) << "axis " << i;
}

std::string differenceWith(const std::string& file, const std::string& more = "") {
  return sceneWith(R"({"type": "csg", "name": "holed", "op": "difference", "material": "white", "children": [
  {"type": "mesh", "name": "cube", "file": ")" + file + R"(", "transform": {"translate": [10, 0, 0]})" + more + R"(},
  {"type": "sphere", "center": [10, 0, 0], "radius": 0.5}]})");
}

TEST(SceneLoaderCsgMesh, ReadsAClosedMeshLeaf) {
  Diagnostics diagnostics;
  const Result<Scene> r = parse(differenceWith("csg_cube.obj"), diagnostics);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r.value().csgs.size(), 1u);
  const CsgTree& tree = r.value().csgs[0];
  ASSERT_EQ(tree.meshes.size(), 1u);
  EXPECT_EQ(tree.meshes[0].triangleCount(), 12u);
  EXPECT_EQ(tree.meshes[0].bounds().lower, Vec3(-1.0f));  // the file's own space
  const CsgNode& leaf = tree.node(tree.child(tree.node(tree.root), 0));
  EXPECT_EQ(leaf.kind, CsgNodeKind::Mesh);
  EXPECT_EQ(leaf.name, "cube");
  EXPECT_EQ(leaf.worldFromNode.point(Vec3(0.0f)), Vec3(10, 0, 0));
  EXPECT_EQ(diagnostics.count("csg-mesh-inside-out"), 0u);
  // The difference's box is its first operand's: the cube moved to x = 10.
  const Bounds3 b = r.value().bounds();
  expectNearVec(b.lower, Vec3(9, -1, -1));
  expectNearVec(b.upper, Vec3(11, 1, 1));
}

TEST(SceneLoaderCsgMesh, OpenMeshIsAnErrorNamingObjectAndFile) {
  const std::string json = differenceWith("csg_cube_open.obj");
  expectErrorAt(json, "\"csg_cube_open.obj\"",
                {"CSG leaf \"cube\"", "csg_cube_open.obj", "not a closed solid", "belongs to 1 triangle"});
}

TEST(SceneLoaderCsgMesh, InconsistentlyWoundMeshIsAnError) {
  const std::string json = differenceWith("csg_cube_flipped_face.obj");
  expectErrorAt(json, "\"csg_cube_flipped_face.obj\"",
                {"CSG leaf \"cube\"", "csg_cube_flipped_face.obj", "inconsistent orientation"});
}

TEST(SceneLoaderCsgMesh, InsideOutMeshIsTurnedOverWithAWarning) {
  Diagnostics diagnostics;
  const Result<Scene> r = parse(differenceWith("csg_cube_inside_out.obj"), diagnostics);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(diagnostics.count("csg-mesh-inside-out"), 1u);
  const TriangleMesh& m = r.value().csgs[0].meshes[0];
  // Turned over: the first triangle (-z face) now faces -z again.
  const Vec3 n = glm::cross(m.positions[m.indices[1]] - m.positions[m.indices[0]],
                            m.positions[m.indices[2]] - m.positions[m.indices[0]]);
  EXPECT_LT(n.z, 0.0f);
}

TEST(SceneLoaderCsgMesh, MissingMeshFileIsAnErrorAtTheFile) {
  expectErrorAt(differenceWith("no_such_cube.obj"), "\"no_such_cube.obj\"", {"no_such_cube.obj"});
}

TEST(SceneLoaderCsgMesh, UnknownKeyOnAMeshLeafIsRefused) {
  const std::string json = differenceWith("csg_cube.obj", R"(, "vertices": [])");
  expectErrorAt(json, "\"vertices\"", {"vertices"});
}

TEST(SceneBounds, IncludeCsgTreesFollowingTheOperation) {
  Diagnostics diagnostics;
  const Result<Scene> r = parse(sceneWith(R"({"type": "csg", "op": "intersection", "material": "white", "children": [
    {"type": "box", "min": [0, 0, 0], "max": [4, 4, 4]}, {"type": "sphere", "center": [4, 4, 4], "radius": 1}]},
    {"type": "csg", "op": "union", "material": "white", "children": [
    {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0]}, {"type": "sphere", "center": [-5, 0, 0], "radius": 1}]})"),
                                diagnostics);
  ASSERT_TRUE(r.ok()) << r.error().message;
  // The intersection's box is the overlap [3, 4]^3; the union with a
  // half-space is unbounded and counts with its bounded leaves only.
  const Bounds3 b = r.value().bounds();
  expectNearVec(b.lower, Vec3(-6, -1, -1));
  expectNearVec(b.upper, Vec3(4, 4, 4));
}

}  // namespace
}  // namespace penumbra::test
