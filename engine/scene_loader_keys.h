#pragma once
// Internal to the scene loader: the keys each object of a scene file takes,
// written once. The section readers, the object walker and the CSG reader
// build their ObjectReaders from these lists, and the schema test
// (tests/engine) compares them with scenes/penumbra.schema.json, so that a
// key the loader takes and the schema does not list (or the other way
// round) fails a test.
#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <string_view>

namespace penumbra::scene_detail::keys {

using KeyList = std::span<const std::string_view>;

inline constexpr std::array<std::string_view, 8> kScene{
    "$schema", "format", "camera", "render", "materials", "objects", "lights", "radiosity"};
inline constexpr std::array<std::string_view, 7> kCamera{
    "eye", "look_at", "up", "fov_y", "resolution", "lens_radius", "focus_distance"};
inline constexpr std::array<std::string_view, 13> kRender{
    "spp", "max_depth", "seed", "integrator", "min_weight", "light_samples", "filter", "exposure", "tone_map",
    "ambient", "fresnel", "adaptive", "sampler"};
inline constexpr std::array<std::string_view, 2> kFilter{"type", "radius"};
inline constexpr std::array<std::string_view, 13> kRadiosity{
    "max_element_area", "max_element_edge", "tessellation_tolerance", "form_factors", "hemicube_resolution",
    "hemicube_subdivide", "raycast_samples", "solver", "tolerance", "max_iterations", "adaptive_threshold",
    "adaptive_passes", "max_elements"};
inline constexpr std::array<std::string_view, 10> kMaterial{
    "diffuse", "emission", "specular", "shininess", "mirror", "transmission", "ior", "absorption", "texture",
    "checker"};
inline constexpr std::array<std::string_view, 4> kTransform{"translate", "rotate", "scale", "matrix"};

/// What every object and CSG node takes besides its own keys.
inline constexpr std::array<std::string_view, 4> kEveryObject{"type", "name", "material", "transform"};

/// kEveryObject followed by `own`.
template <std::size_t N>
constexpr std::array<std::string_view, kEveryObject.size() + N> objectKeys(const std::string_view (&own)[N]) {
  std::array<std::string_view, kEveryObject.size() + N> all{};
  std::copy(kEveryObject.begin(), kEveryObject.end(), all.begin());
  std::copy(own, own + N, all.begin() + kEveryObject.size());
  return all;
}

inline constexpr auto kPolygon = objectKeys({"vertices", "non_planar"});  // and quads
inline constexpr auto kSphere = objectKeys({"center", "radius"});
inline constexpr auto kBox = objectKeys({"min", "max"});
inline constexpr auto kCylinder = objectKeys({"base", "top", "radius"});
inline constexpr auto kCone = objectKeys({"base", "base_radius", "top", "top_radius"});
inline constexpr auto kPlane = objectKeys({"point", "normal"});
inline constexpr auto kTorus = objectKeys({"major_radius", "minor_radius"});
inline constexpr auto kMesh = objectKeys({"file", "smooth"});
inline constexpr auto kGroup = objectKeys({"children"});
inline constexpr auto kCsg = objectKeys({"op", "children"});

struct ObjectKind {
  std::string_view type;  // the object's "type"
  KeyList keys;
};

/// Every object type, in the objects list or in a CSG tree, with its keys.
inline constexpr std::array<ObjectKind, 11> kObjectKinds{{{"quad", kPolygon},
                                                          {"polygon", kPolygon},
                                                          {"sphere", kSphere},
                                                          {"box", kBox},
                                                          {"cylinder", kCylinder},
                                                          {"cone", kCone},
                                                          {"plane", kPlane},
                                                          {"torus", kTorus},
                                                          {"mesh", kMesh},
                                                          {"group", kGroup},
                                                          {"csg", kCsg}}};

/// The types the objects list takes, and those a CSG tree takes as operands
/// (no group; the torus only there), in the order messages list them.
inline constexpr std::array<std::string_view, 10> kObjectTypes{
    "quad", "polygon", "sphere", "box", "cylinder", "cone", "plane", "mesh", "group", "csg"};
inline constexpr std::array<std::string_view, 8> kCsgOperandTypes{
    "csg", "sphere", "box", "cylinder", "cone", "plane", "torus", "mesh"};

/// The keys of an object of `type`, one of kObjectKinds' types.
constexpr KeyList objectKeysOf(std::string_view type) {
  for (const ObjectKind& kind : kObjectKinds)
    if (kind.type == type) return kind.keys;
  return {};
}

}  // namespace penumbra::scene_detail::keys
