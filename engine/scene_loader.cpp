#include "engine/scene_loader.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/input_file.h"
#include "engine/json_source.h"
#include "engine/scene_loader_keys.h"
#include "engine/scene_loader_parts.h"

namespace penumbra {
namespace {

using scene_detail::Node;
using scene_detail::ObjectReader;

void checkFormat(const Node& root) {
  if (!root.json().is_object())
    root.fail(fmt::format("a scene file holds one JSON object, got {}", scene_detail::describe(root.json())),
              fmt::format("start it with {{\"format\": \"{}\", ...", kSceneFormat));
  if (!root.json().contains("format"))
    root.fail("the scene has no \"format\"", fmt::format("add \"format\": \"{}\" as its first key", kSceneFormat));
  const Node format = root.member("format");
  const std::string version = scene_detail::readString(format);
  if (version != kSceneFormat)
    format.fail(fmt::format("unsupported format \"{}\"", version),
                fmt::format("this build reads \"{}\" only", kSceneFormat));
}

// An emissive polygon whose front looks away from every other object lights
// nothing; almost always its vertices are listed the wrong way round.
void warnAboutEmittersFacingNothing(const Scene& scene, Diagnostics& diagnostics) {
  for (const ShapeInstance& s : scene.shapes)
    if (s.shape.kind == ShapeKind::Plane) return;  // an infinite plane is in front of almost anything
  const Bounds3 b = scene.bounds();
  if (b.empty()) return;
  const float tolerance = 1e-4f * glm::length(b.diagonal());
  for (const Polygon& p : scene.polygons) {
    if (!scene.materials[p.material].isEmissive()) continue;
    const Vec3 n = p.normal();
    bool somethingInFront = false;
    for (int corner = 0; corner < 8 && !somethingInFront; ++corner) {
      const Vec3 c((corner & 1) ? b.upper.x : b.lower.x, (corner & 2) ? b.upper.y : b.lower.y,
                   (corner & 4) ? b.upper.z : b.lower.z);
      somethingInFront = glm::dot(c - p.vertices[0], n) > tolerance;
    }
    if (!somethingInFront)
      diagnostics.warn("emitter-faces-nothing",
                       fmt::format("emissive polygon \"{}\" faces away from the rest of the scene: only its front "
                                   "(the side from which its vertices run counter-clockwise) emits, and nothing is "
                                   "there; reverse its vertex order to light the scene",
                                   p.name));
  }
}

void warnAboutMaterialsAndLight(const Scene& scene, const scene_detail::MaterialUse& used, Diagnostics& diagnostics) {
  bool emitterUsed = false;
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    if (!used[i])
      diagnostics.warn("unused-material", fmt::format("material \"{}\" is defined but no object uses it",
                                                      scene.materialNames[i]));
    emitterUsed = emitterUsed || (used[i] && scene.materials[i].isEmissive());
  }
  if (!emitterUsed && scene.lights.count() == 0)
    diagnostics.warn("no-light", fmt::format("{}: the scene has no light (no lights and no object with an emissive "
                                             "material), so it renders black",
                                             scene.sourcePath.string()));
}

Scene buildScene(const JsonSource& source, const std::filesystem::path& name, Diagnostics& diagnostics) {
  const Node root(source, source.root(), "");
  checkFormat(root);
  const ObjectReader r(root, "the scene", scene_detail::keys::kScene);
  if (const auto schema = r.get("$schema")) scene_detail::readString(*schema);  // for editors; not read further

  Scene scene;
  scene.sourcePath = name;
  scene_detail::readCamera(r.require("camera"), scene.camera);
  if (const auto n = r.get("render")) scene_detail::readRenderSettings(*n, scene.render);
  if (const auto n = r.get("radiosity")) scene_detail::readRadiositySettings(*n, scene.radiosity);
  if (const auto n = r.get("materials")) scene_detail::readMaterials(*n, scene, diagnostics);
  scene_detail::MaterialUse used(scene.materials.size(), false);
  const std::filesystem::path folder = name.parent_path();
  if (const auto n = r.get("objects")) scene_detail::readObjects(*n, scene, folder, diagnostics, used);
  if (const auto n = r.get("lights")) scene_detail::readLights(*n, scene.lights);

  warnAboutMaterialsAndLight(scene, used, diagnostics);
  warnAboutEmittersFacingNothing(scene, diagnostics);
  return scene;
}

}  // namespace

Result<SceneOverride> parseSceneOverride(std::string_view assignment, std::string origin) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string_view::npos || equals == 0)
    return Error{fmt::format("{}: expected KEY=VALUE with the key as a dotted path, e.g. camera.fov_y=30", origin)};
  const std::string_view key = assignment.substr(0, equals);
  if (key.front() == '.' || key.back() == '.' || key.find("..") != std::string_view::npos)
    return Error{fmt::format("{}: \"{}\" is not a dotted path of keys", origin, key)};
  return SceneOverride{std::string(key), std::string(assignment.substr(equals + 1)), std::move(origin)};
}

namespace {

std::string dottedToPointer(const std::string& dotted) {
  std::string pointer;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const std::size_t dot = std::min(dotted.find('.', start), dotted.size());
    pointer += fmt::format("/{}", jsonPointerToken(dotted.substr(start, dot - start)));
    start = dot + 1;
  }
  return pointer;
}

void applyOverrides(JsonSource& source, const std::vector<SceneOverride>& overrides) {
  for (const SceneOverride& o : overrides) {
    // JSON where it is JSON; anything else ("path", "red") is the string itself.
    OrderedJson value = OrderedJson::parse(o.value, nullptr, false);
    if (value.is_discarded()) value = o.value;
    source.override(dottedToPointer(o.path), std::move(value), o.origin);
  }
}

}  // namespace

Result<Scene> parseScene(std::string_view json, const std::filesystem::path& nameForMessages,
                         Diagnostics& diagnostics, const std::vector<SceneOverride>& overrides) {
  try {
    JsonSource source = JsonSource::parse(json, nameForMessages.string());
    applyOverrides(source, overrides);
    return buildScene(source, nameForMessages, diagnostics);
  } catch (const InputError& e) {
    return Error{e.what()};
  } catch (const std::exception& e) {
    // Out of memory or a filesystem failure: still one message, never a throw.
    return Error{fmt::format("{}: {}", nameForMessages.string(), e.what())};
  }
}

Result<Scene> loadScene(const std::filesystem::path& file, Diagnostics& diagnostics,
                        const std::vector<SceneOverride>& overrides) {
  if (Status s = checkInputFile(file, "scene file", kMaxSceneFileBytes,
                                "keep large meshes in their own files (objects of \"type\": \"mesh\")");
      !s)
    return s.error();
  std::ifstream in(file, std::ios::binary);
  if (!in)
    return Error{fmt::format("{}: cannot open the scene file: {}", file.string(), std::strerror(errno))};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{fmt::format("{}: cannot read the scene file", file.string())};
  return parseScene(text.str(), file, diagnostics, overrides);
}

}  // namespace penumbra
