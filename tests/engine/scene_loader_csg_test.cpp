#include "engine/scene_loader_csg.h"

#include <gtest/gtest.h>

#include "engine/scene_loader.h"
#include "engine/scene_loader_parts.h"

namespace penumbra::scene_detail {
namespace {

/// Reads the first object of {"objects": [...]} as a CSG tree, with materials
/// "a" = 0 and "b" = 1 and a minimal shape reader (the loader's own is the object walker's).
struct Parsed {
  CsgTree tree;
  std::string error;
};

Parsed readFirst(const std::string& objects) {
  const std::string text = "{\"objects\": [" + objects + "]}";
  try {
    const JsonSource source = JsonSource::parse(text, "scene.json");
    const Node root(source, source.root(), "");
    CsgReadContext context;
    context.resolveMaterial = [](const Node& n) -> MaterialId {
      const std::string name = readString(n);
      if (name == "a") return 0;
      if (name == "b") return 1;
      n.fail("material \"" + name + "\" is not defined");
    };
    context.readShape = [](const ObjectReader& r, const std::string& type) -> Shape {
      const auto vec = [&](const char* key, Vec3 d) { return r.has(key) ? readVec3(r.node().member(key)) : d; };
      if (type == "sphere")
        return Sphere{vec("center", Vec3(0.0f)), r.has("radius") ? readFloat(r.node().member("radius")) : 1.0f};
      return Box{vec("min", Vec3(0.0f)), vec("max", Vec3(1.0f))};
    };
    return {readCsgTree(root.member("objects").element(0), context), {}};
  } catch (const InputError& e) {
    return {{}, e.where().str() + ": " + e.what()};
  }
}

TEST(SceneLoaderCsg, ReadsNestedTreeWithTransformsAndMaterials) {
  const Parsed p = readFirst(R"({"type": "csg", "op": "difference", "material": "a",
      "transform": {"translate": [0, 1, 0]},
      "children": [
        {"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1]},
        {"type": "csg", "op": "union", "material": "b", "transform": {"scale": 2},
         "children": [{"type": "sphere", "radius": 0.25}, {"type": "torus", "major_radius": 0.5, "minor_radius": 0.1}]}
      ]})");
  ASSERT_EQ(p.error, "");
  const CsgTree& t = p.tree;
  ASSERT_EQ(t.nodes.size(), 5u);
  const CsgNode& root = t.node(t.root);
  EXPECT_EQ(root.op, CsgOp::Difference);
  ASSERT_EQ(root.childCount, 2u);
  const CsgNode& box = t.node(t.child(root, 0));
  EXPECT_EQ(box.kind, CsgNodeKind::Shape);
  EXPECT_FLOAT_EQ(box.worldFromNode.point(Vec3(0.0f)).y, 1.0f);
  const CsgNode& inner = t.node(t.child(root, 1));
  EXPECT_EQ(inner.op, CsgOp::Union);
  const CsgNode& torus = t.node(t.child(inner, 1));
  EXPECT_EQ(torus.kind, CsgNodeKind::Torus);
  EXPECT_FLOAT_EQ(torus.torus.majorRadius, 0.5f);
  // translate(0,1,0) * scale(2): a point at x = 1 in the torus's space lands at (2, 1, 0).
  EXPECT_FLOAT_EQ(torus.worldFromNode.point(Vec3(1, 0, 0)).x, 2.0f);
  EXPECT_FLOAT_EQ(torus.worldFromNode.point(Vec3(1, 0, 0)).y, 1.0f);
  const auto materials = csgLeafMaterials(t);
  EXPECT_EQ(materials[t.child(root, 0)], 0u);
  EXPECT_EQ(materials[t.child(inner, 1)], 1u);  // the inner node's own material wins
  EXPECT_EQ(csgTreeProblem(t), "");
}

TEST(SceneLoaderCsg, ErrorsNameThePlace) {
  EXPECT_NE(readFirst(R"({"type": "csg", "op": "union", "material": "a", "children": []})")
                .error.find("scene.json:1:"), std::string::npos);
  EXPECT_NE(readFirst(R"({"type": "csg", "op": "union", "material": "a", "children": []})").error.find("needs children"),
            std::string::npos);
  EXPECT_NE(readFirst(R"({"type": "csg", "op": "difference", "material": "a", "children": [{"type": "box"}]})")
                .error.find("at least two children"),
            std::string::npos);
  EXPECT_NE(readFirst(R"({"type": "csg", "op": "merge", "material": "a", "children": [{"type": "box"}]})")
                .error.find("union"),
            std::string::npos);  // the choices are listed
  EXPECT_NE(readFirst(R"({"type": "csg", "op": "union", "material": "a",
                          "children": [{"type": "box", "transform": {"scale": [1, 0, 1]}}]})")
                .error.find("degenerate"),
            std::string::npos);
  EXPECT_NE(readFirst(R"({"type": "csg", "op": "union", "children": [{"type": "box"}]})").error.find("no \"material\""),
            std::string::npos);
  EXPECT_NE(readFirst(R"({"type": "csg", "op": "union", "material": "a", "children": [{"type": "mesh", "file": "x.obj"}]})")
                .error.find("mesh"),
            std::string::npos);
  EXPECT_NE(readFirst(R"({"type": "csg", "op": "union", "material": "a",
                          "children": [{"type": "torus", "major_radius": 1, "minor_radius": 2}]})")
                .error.find("no hole"),
            std::string::npos);
  EXPECT_NE(readFirst(R"({"type": "csg", "op": "union", "material": "a", "children": [{"type": "box", "radius": 1}]})")
                .error.find("radius"),
            std::string::npos);  // unknown keys are refused
}

TEST(SceneLoaderCsg, OversizedTreeIsRefusedAtLoad) {
  std::string children;
  for (int i = 0; i <= kCsgMaxSpans; ++i) children += std::string(i ? ", " : "") + R"({"type": "sphere"})";
  const Parsed p = readFirst(R"({"type": "csg", "op": "union", "material": "a", "children": [)" + children + "]}");
  EXPECT_NE(p.error.find("spans"), std::string::npos) << p.error;
  EXPECT_NE(p.error.find("scene.json:1:"), std::string::npos) << p.error;
}

TEST(SceneLoaderCsg, SceneFileCarriesTheTreeThroughGroups) {
  const std::string json = R"({"format": "penumbra/1",
    "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"white": {"diffuse": [0.5, 0.5, 0.5]}, "red": {"diffuse": [0.6, 0.1, 0.1]}},
    "objects": [{"type": "group", "material": "white", "transform": {"translate": [5, 0, 0]}, "children": [
      {"type": "csg", "name": "holed", "op": "difference", "children": [
        {"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1]},
        {"type": "cylinder", "base": [0, -2, 0], "top": [0, 2, 0], "radius": 0.5, "material": "red"}]}]}]})";
  Diagnostics diagnostics;
  const Result<Scene> scene = parseScene(json, "csg.json", diagnostics);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  ASSERT_EQ(scene->csgs.size(), 1u);
  const CsgTree& t = scene->csgs[0];
  EXPECT_EQ(t.name, "holed");
  const CsgNode& root = t.node(t.root);
  const auto materials = csgLeafMaterials(t);
  EXPECT_EQ(materials[t.child(root, 0)], scene->findMaterial("white"));  // from the group
  EXPECT_EQ(materials[t.child(root, 1)], scene->findMaterial("red"));
  EXPECT_EQ(t.node(t.child(root, 1)).shape.kind, ShapeKind::Cylinder);
  EXPECT_FLOAT_EQ(t.node(t.child(root, 0)).worldFromNode.point(Vec3(0.0f)).x, 5.0f);
  EXPECT_TRUE(scene->shapes.empty());  // the leaves are the tree's, not separate shapes
}

}  // namespace
}  // namespace penumbra::scene_detail
