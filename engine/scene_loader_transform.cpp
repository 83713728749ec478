// "transform": {"translate", "rotate", "scale"} composed as M = T * R * S
// (scale first, then rotate, then translate), or {"matrix"}: 4 rows of 4.
#include <fmt/format.h>

#include "engine/scene_loader_keys.h"
#include "engine/scene_loader_parts.h"

namespace penumbra::scene_detail {
namespace {

Transform readRotation(const Node& node) {
  const ObjectReader r(node, "a rotation", {"axis", "degrees"});
  const Node axisNode = r.require("axis");
  const Vec3 axis = readVec3(axisNode);
  if (axis == Vec3(0.0f)) axisNode.fail("the rotation axis is the zero vector", "use e.g. [0, 1, 0]");
  return Transform::rotate(radians(readFloat(r.require("degrees"))), axis);
}

Mat4 readMatrix(const Node& node) {
  const OrderedJson& j = node.json();
  if (!j.is_array() || j.size() != 4)
    node.fail(fmt::format("expected 4 rows of 4 numbers (row-major), got {}", describe(j)));
  Mat4 m(1.0f);
  for (int row = 0; row < 4; ++row) {
    const Node rowNode = node.element(std::size_t(row));
    if (!rowNode.json().is_array() || rowNode.json().size() != 4)
      rowNode.fail(fmt::format("expected a row of 4 numbers, got {}", describe(rowNode.json())));
    for (int col = 0; col < 4; ++col) m[col][row] = readFloat(rowNode.element(std::size_t(col)));  // glm is column-major
  }
  if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f)
    node.element(3).fail("the matrix is not affine", "its last row must be [0, 0, 0, 1]");
  return m;
}

}  // namespace

Transform readTransform(const Node& node) {
  const ObjectReader r(node, "a transform", keys::kTransform);
  if (const auto matrix = r.get("matrix")) {
    if (r.has("translate") || r.has("rotate") || r.has("scale"))
      matrix->failAtKey("\"matrix\" cannot be combined with translate, rotate or scale",
                        "give either the matrix or the translate/rotate/scale parts");
    const Mat4 m = readMatrix(*matrix);
    if (Transform::isDegenerate(m))
      matrix->fail("the matrix is degenerate (singular or nearly so), so the object would collapse",
                   "its upper-left 3x3 part must be invertible");
    return Transform(m);
  }

  Transform rotation;
  if (const auto rotate = r.get("rotate")) {
    if (rotate->json().is_array()) {
      // Listed rotations apply in order: the first one acts on the object first.
      for (std::size_t i = 0; i < rotate->json().size(); ++i) rotation = readRotation(rotate->element(i)) * rotation;
    } else {
      rotation = readRotation(*rotate);
    }
  }
  Vec3 scale(1.0f);
  std::optional<Node> scaleNode = r.get("scale");
  if (scaleNode) scale = scaleNode->json().is_number() ? Vec3(readFloat(*scaleNode)) : readVec3(*scaleNode);
  Vec3 translate(0.0f);
  if (const auto n = r.get("translate")) translate = readVec3(*n);

  const Transform t = Transform::translate(translate) * rotation * Transform::scale(scale);
  if (Transform::isDegenerate(t.m))
    (scaleNode ? *scaleNode : node)
        .fail(fmt::format("the transform is degenerate (scale {}), so the object would collapse", vec3Text(scale)),
              "give every axis a non-zero scale");
  return t;
}

}  // namespace penumbra::scene_detail
