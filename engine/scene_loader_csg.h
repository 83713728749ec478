#pragma once
// Internal to the scene loader: {"type": "csg"} objects, read into a CsgTree.
// Kept apart from the object walker, which hands in what it owns: how it
// reads an analytic shape's parameters and how it resolves material names.
#include <functional>
#include <optional>
#include <string>

#include "engine/csg_tree.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader_reader.h"

namespace penumbra::scene_detail {

struct CsgReadContext {
  Transform worldFromParent;                // the enclosing groups' transforms
  std::optional<MaterialId> material;       // the nearest enclosing group's material
  std::function<MaterialId(const Node&)> resolveMaterial;  // a "material" value to its id
  /// Reads the parameters of a sphere, box, cylinder, cone or plane object.
  std::function<Shape(const ObjectReader&, const std::string& type)> readShape;
  /// Imports a mesh object's "file" (with its "smooth"), in the file's own space.
  std::function<TriangleMesh(const ObjectReader&)> readMesh;
  Diagnostics* diagnostics = nullptr;  // for the warning when a mesh leaf is wound inside out
};

/// The whole tree under a csg object: n-ary "union" and "intersection",
/// "difference" (the first child minus the rest), nested csg objects, and
/// leaves of type sphere, box, cylinder, cone, plane, torus or mesh (a closed
/// triangle mesh, used as the solid it bounds); every node may carry a
/// "name", "material" and "transform". Throws InputError at the offending
/// value: an empty tree, a difference of one child, an unknown op, a
/// degenerate transform, a leaf without a material, an open or inconsistently
/// wound mesh (at its "file", naming the object and the file), a group
/// operand, or a tree larger than the tracer's fixed buffers hold. A closed
/// mesh wound inside out (negative volume) is turned over with a warning.
CsgTree readCsgTree(const Node& node, const CsgReadContext& context);

}  // namespace penumbra::scene_detail
