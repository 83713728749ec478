// A scene built call by call into the document a scene file holds, so that
// the loader checks it and its messages are the loader's; meshes from arrays,
// which the file format has no key for, are checked here and added after.
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "api/access.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader.h"

namespace penumbra::api {
namespace {

using Json = nlohmann::json;

Json vec(const Vec3& v) { return Json::array({v[0], v[1], v[2]}); }

struct ArrayMesh {
  std::string name, material;
  std::vector<float> positions;
  std::vector<std::uint32_t> indices;
};

// The message names the mesh as the loader names an object.
Status addMesh(penumbra::Scene& scene, const ArrayMesh& m) {
  const std::string where = "mesh \"" + m.name + "\": ";
  if (m.positions.size() % 3 != 0) return Status::error(where + "positions hold x, y, z per vertex: their count must be a multiple of 3");
  if (m.indices.size() % 3 != 0 || m.indices.empty())
    return Status::error(where + "indices hold three per triangle: their count must be a positive multiple of 3");
  const std::size_t vertices = m.positions.size() / 3;
  for (std::size_t k = 0; k < m.indices.size(); ++k)
    if (m.indices[k] >= vertices)
      return Status::error(where + "index " + std::to_string(m.indices[k]) + " of triangle " + std::to_string(k / 3) +
                           " is out of range (the mesh has " + std::to_string(vertices) + " vertices)");
  for (float p : m.positions)
    if (!std::isfinite(p)) return Status::error(where + "a position is not finite");
  const std::optional<MaterialId> material = scene.findMaterial(m.material);
  if (!material) return Status::error(where + "material \"" + m.material + "\" is not in the scene's materials");
  TriangleMesh mesh;
  mesh.name = m.name;
  for (std::size_t v = 0; v < vertices; ++v)
    mesh.positions.emplace_back(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
  mesh.indices = m.indices;
  mesh.smoothShading = false;
  mesh.padForEmbree();
  scene.meshInstances.push_back({std::uint32_t(scene.meshes.size()), Transform(), *material, m.name});
  scene.meshes.push_back(std::move(mesh));
  return {};
}

}  // namespace

struct SceneBuilder::Impl {
  Json doc = {{"format", "penumbra/1"}, {"materials", Json::object()}, {"objects", Json::array()}};
  std::vector<SceneOverride> sets;
  std::vector<ArrayMesh> meshes;
  std::vector<std::string> problems;  // reported by build()
};

SceneBuilder::SceneBuilder() : impl_(std::make_unique<Impl>()) {}
SceneBuilder::~SceneBuilder() = default;
SceneBuilder::SceneBuilder(const SceneBuilder& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
SceneBuilder& SceneBuilder::operator=(const SceneBuilder& o) {
  *impl_ = *o.impl_;
  return *this;
}

SceneBuilder& SceneBuilder::camera(const Vec3& eye, const Vec3& lookAt, const Vec3& up, double fovYDegrees, int width,
                                   int height) {
  impl_->doc["camera"] = {{"eye", vec(eye)}, {"look_at", vec(lookAt)}, {"up", vec(up)},
                          {"fov_y", fovYDegrees}, {"resolution", {width, height}}};
  return *this;
}

SceneBuilder& SceneBuilder::set(const std::string& key, const std::string& value) {
  impl_->sets.push_back({key, value, "set(\"" + key + "\", \"" + value + "\")"});
  return *this;
}

SceneBuilder& SceneBuilder::material(const std::string& name, const Vec3& diffuse, const Vec3& emission) {
  Json m = {{"diffuse", vec(diffuse)}};
  if (emission[0] != 0.0 || emission[1] != 0.0 || emission[2] != 0.0) m["emission"] = vec(emission);
  impl_->doc["materials"][name] = m;
  return *this;
}

SceneBuilder& SceneBuilder::materialJson(const std::string& name, const std::string& text) {
  Json m = Json::parse(text, nullptr, false);
  if (m.is_discarded()) impl_->problems.push_back("materialJson(\"" + name + "\"): not JSON: " + text);
  else impl_->doc["materials"][name] = m;
  return *this;
}

SceneBuilder& SceneBuilder::polygon(const std::string& name, const std::string& material, std::span<const double> xyz) {
  Json vertices = Json::array();
  for (std::size_t k = 0; k + 2 < xyz.size(); k += 3) vertices.push_back({xyz[k], xyz[k + 1], xyz[k + 2]});
  if (xyz.size() % 3 != 0) impl_->problems.push_back("polygon \"" + name + "\": vertices hold x, y, z each: their count must be a multiple of 3");
  impl_->doc["objects"].push_back({{"type", vertices.size() == 4 ? "quad" : "polygon"}, {"name", name},
                                   {"material", material}, {"vertices", vertices}});
  return *this;
}

SceneBuilder& SceneBuilder::sphere(const std::string& name, const std::string& material, const Vec3& center,
                                   double radius) {
  impl_->doc["objects"].push_back(
      {{"type", "sphere"}, {"name", name}, {"material", material}, {"center", vec(center)}, {"radius", radius}});
  return *this;
}

SceneBuilder& SceneBuilder::box(const std::string& name, const std::string& material, const Vec3& min, const Vec3& max) {
  impl_->doc["objects"].push_back(
      {{"type", "box"}, {"name", name}, {"material", material}, {"min", vec(min)}, {"max", vec(max)}});
  return *this;
}

SceneBuilder& SceneBuilder::objectJson(const std::string& text) {
  Json o = Json::parse(text, nullptr, false);
  if (o.is_discarded()) impl_->problems.push_back("objectJson: not JSON: " + text);
  else impl_->doc["objects"].push_back(o);
  return *this;
}

SceneBuilder& SceneBuilder::mesh(const std::string& name, const std::string& material, std::span<const float> positions,
                                 std::span<const std::uint32_t> indices) {
  impl_->meshes.push_back({name, material, {positions.begin(), positions.end()}, {indices.begin(), indices.end()}});
  return *this;
}

SceneBuilder& SceneBuilder::pointLight(const std::string& name, const Vec3& position, const Vec3& intensity) {
  impl_->doc["lights"].push_back(
      {{"type", "point"}, {"name", name}, {"position", vec(position)}, {"intensity", vec(intensity)}});
  return *this;
}

SceneBuilder& SceneBuilder::lightJson(const std::string& text) {
  Json l = Json::parse(text, nullptr, false);
  if (l.is_discarded()) impl_->problems.push_back("lightJson: not JSON: " + text);
  else impl_->doc["lights"].push_back(l);
  return *this;
}

std::string SceneBuilder::json() const { return impl_->doc.dump(2) + "\n"; }

Result<Scene> SceneBuilder::build() const {
  return guarded([&]() -> Result<Scene> {
    if (!impl_->problems.empty()) return Status::error(impl_->problems.front());
    Diagnostics diagnostics;
    // Line and column in messages count in json()'s text.
    penumbra::Result<penumbra::Scene> parsed = parseScene(json(), "scene-builder.json", diagnostics, impl_->sets);
    if (!parsed) return Status::error(parsed.error().message);
    auto state = std::make_shared<SceneState>();
    state->scene = std::move(parsed.value());
    for (const ArrayMesh& m : impl_->meshes)
      if (Status s = addMesh(state->scene, m); !s) return s;
    for (const std::string& line : diagnostics.summary()) state->warnings += line + "\n";
    return Access::wrap(std::move(state));
  });
}

}  // namespace penumbra::api
