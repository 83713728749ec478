// Scenes from files and from JSON text, through the loader that the CLI uses.
#include <memory>
#include <string>
#include <vector>

#include "api/access.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader.h"

namespace penumbra::api {
namespace {

Result<std::vector<SceneOverride>> parseOverrides(const std::vector<std::string>& assignments) {
  std::vector<SceneOverride> out;
  for (const std::string& a : assignments) {
    penumbra::Result<SceneOverride> o = parseSceneOverride(a, "--set " + a);
    if (!o) return Status::error(o.error().message);
    out.push_back(o.value());
  }
  return out;
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

template <class Load>
Result<Scene> finish(Load&& load) {
  Diagnostics diagnostics;
  penumbra::Result<penumbra::Scene> loaded = load(diagnostics);
  if (!loaded) return Status::error(loaded.error().message);
  auto state = std::make_shared<SceneState>();
  state->scene = std::move(loaded.value());
  state->warnings = joinLines(diagnostics.summary());
  return Access::wrap(std::move(state));
}

}  // namespace

const char* version() { return PENUMBRA_VERSION; }

CancelToken::CancelToken() : state_(std::make_shared<penumbra::CancelToken>()) {}
void CancelToken::cancel() const { static_cast<penumbra::CancelToken*>(state_.get())->request(); }
bool CancelToken::cancelled() const { return static_cast<const penumbra::CancelToken*>(state_.get())->requested(); }

Result<Scene> Scene::load(const std::string& file, const std::vector<std::string>& overrides) {
  return guarded([&]() -> Result<Scene> {
    Result<std::vector<SceneOverride>> o = parseOverrides(overrides);
    if (!o) return o.status();
    return finish([&](Diagnostics& d) { return loadScene(file, d, o.value()); });
  });
}

Result<Scene> Scene::parse(const std::string& json, const std::string& nameForMessages,
                           const std::vector<std::string>& overrides) {
  return guarded([&]() -> Result<Scene> {
    Result<std::vector<SceneOverride>> o = parseOverrides(overrides);
    if (!o) return o.status();
    return finish([&](Diagnostics& d) { return parseScene(json, nameForMessages, d, o.value()); });
  });
}

int Scene::width() const { return Access::state(*this).scene.camera.width; }
int Scene::height() const { return Access::state(*this).scene.camera.height; }
const std::string& Scene::warnings() const { return Access::state(*this).warnings; }

}  // namespace penumbra::api
