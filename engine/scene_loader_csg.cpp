#include "engine/scene_loader_csg.h"

#include <fmt/format.h>

#include "engine/diagnostics.h"
#include "engine/mesh_solid.h"
#include "engine/scene_loader_keys.h"
#include "engine/scene_loader_parts.h"

namespace penumbra::scene_detail {
namespace {

constexpr const char* kLeafTypes = "sphere, box, cylinder, cone, plane, torus, mesh or csg";

class CsgReader {
 public:
  CsgReader(const CsgReadContext& context, CsgTree& tree) : context_(context), tree_(tree) {}

  /// Reads one node and everything below it; returns its index in tree_.nodes.
  std::uint32_t read(const Node& node, const Transform& worldFromParent, std::optional<MaterialId> inherited) {
    if (!node.json().is_object())
      node.fail(fmt::format("expected a CSG operand {{\"type\": ...}}, got {}", describe(node.json())),
                fmt::format("use an object of type {}", kLeafTypes));
    if (!node.json().contains("type")) node.fail("a CSG operand needs a \"type\"", fmt::format("use {}", kLeafTypes));
    const Node typeNode = node.member("type");
    if (typeNode.json().is_string() && typeNode.json() == "group")
      typeNode.fail("a group cannot be a CSG operand",
                    fmt::format("use one of {}; a union (\"op\": \"union\") groups solids", kLeafTypes));
    const std::string type = readChoice(typeNode, keys::kCsgOperandTypes);
    const ObjectReader r(node, type == "csg" ? "a csg object" : "a " + type, keys::objectKeysOf(type));

    Transform world = worldFromParent;
    if (const auto t = r.get("transform")) {
      world = worldFromParent * readTransform(*t);
      if (Transform::isDegenerate(world.m))
        t->fail("combined with the enclosing nodes' transforms, this transform is degenerate",
                "check the scales along the CSG tree and its groups");
    }
    std::optional<MaterialId> own;
    if (const auto m = r.get("material")) own = context_.resolveMaterial(*m);
    const std::optional<MaterialId> material = own ? own : inherited;
    const std::string name = r.has("name") ? readString(node.member("name")) : node.path();

    std::uint32_t index;
    if (type == "csg") {
      index = readOperation(r, world, material);
    } else {
      if (!material)
        node.fail(fmt::format("this CSG {} has no \"material\"", type),
                  "name one on it, on an enclosing CSG node or on an enclosing group");
      if (type == "mesh") index = tree_.addMesh(readSolidMesh(r, name), world);
      else if (type == "torus") index = tree_.addTorus(readTorus(r), world);
      else index = tree_.addShape(context_.readShape(r, type), world);
    }
    CsgNode& n = tree_.nodes[index];
    n.material = own;
    n.name = name;
    return index;
  }

 private:
  std::uint32_t readOperation(const ObjectReader& r, const Transform& world, std::optional<MaterialId> material) {
    const std::string op = readChoice(r.require("op"), {"union", "intersection", "difference"});
    const Node list = r.require("children");
    if (!list.json().is_array() || list.json().empty())
      list.fail(fmt::format("a CSG {} needs children, got {}", op, describe(list.json())),
                "list the solids to combine: [{\"type\": \"box\", ...}, {\"type\": \"sphere\", ...}]");
    if (op == "difference" && list.json().size() < 2)
      list.fail("a CSG difference needs at least two children (the first minus the rest), got one",
                "add the solids to subtract, or use the child on its own");
    std::vector<std::uint32_t> operands;
    for (std::size_t i = 0; i < list.json().size(); ++i) operands.push_back(read(list.element(i), world, material));
    const CsgOp csgOp = op == "union" ? CsgOp::Union : op == "intersection" ? CsgOp::Intersection : CsgOp::Difference;
    const std::uint32_t index = tree_.addOperation(csgOp, operands);
    tree_.nodes[index].worldFromNode = world;
    return index;
  }

  /// The mesh, checked to bound a solid: closed, consistently wound, outward.
  TriangleMesh readSolidMesh(const ObjectReader& r, const std::string& name) const {
    const Node fileNode = r.require("file");
    if (!context_.readMesh) fileNode.fail("this reader of CSG trees can not load mesh files");
    TriangleMesh mesh = context_.readMesh(r);
    const std::string file = fileNode.json().is_string() ? std::string(fileNode.json()) : mesh.name;
    const std::string problem = closedMeshProblem(mesh);
    if (!problem.empty())
      fileNode.fail(fmt::format("CSG leaf \"{}\": the mesh \"{}\" is not a closed solid: {}", name, file, problem),
                    "a CSG operand must be a closed, consistently wound mesh; mend the file, or use it as a "
                    "plain \"mesh\" object outside the CSG tree");
    if (signedVolume(mesh) < 0.0) {
      reverseWinding(mesh);
      if (context_.diagnostics)
        context_.diagnostics->warn("csg-mesh-inside-out",
                                   fmt::format("{}: CSG leaf \"{}\": the mesh \"{}\" is wound inside out (clockwise "
                                               "seen from outside); it was turned over",
                                               fileNode.where().str(), name, file));
    }
    return mesh;
  }

  static Torus readTorus(const ObjectReader& r) {
    const auto positive = [&](const char* key, float fallback) {
      if (!r.has(key)) return fallback;
      const Node n = r.node().member(key);
      const float v = readFloat(n);
      if (!(v > 0.0f)) n.fail(fmt::format("{} is {}, but a torus's radii must be positive", key, number(v)));
      return v;
    };
    const Torus t{positive("major_radius", 1.0f), positive("minor_radius", 0.25f)};
    if (!(t.minorRadius < t.majorRadius))
      (r.has("minor_radius") ? r.node().member("minor_radius") : r.node())
          .fail(fmt::format("the torus's minor_radius {} is not below its major_radius {}, so it has no hole",
                            number(t.minorRadius), number(t.majorRadius)),
                "make the tube radius (minor_radius) smaller than the ring radius (major_radius)");
    return t;
  }

  const CsgReadContext& context_;
  CsgTree& tree_;
};

}  // namespace

CsgTree readCsgTree(const Node& node, const CsgReadContext& context) {
  CsgTree tree;
  tree.name = node.json().contains("name") && node.json()["name"].is_string()
                  ? std::string(node.json()["name"])
                  : node.path();
  CsgReader reader(context, tree);
  tree.root = reader.read(node, context.worldFromParent, context.material);
  // An enclosing group's material is the tree's default: held by its root.
  CsgNode& root = tree.nodes[tree.root];
  if (!root.material) root.material = context.material;
  // Structure was checked node by node above; what remains is the tree's size.
  const std::string problem = csgTreeProblem(tree);
  if (!problem.empty()) throw InputError(node.where(), problem);
  return tree;
}

}  // namespace penumbra::scene_detail
