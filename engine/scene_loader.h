#pragma once
// Scene files (format "penumbra/1", described in docs/scene-format.md) to
// engine::Scene. The file's scene graph is resolved here: group transforms
// are composed into each leaf, quads and polygons land in world space, a mesh
// file used by several objects is stored once and instanced, and a mesh used
// once has its transform baked in. Every rejection names file:line:col, what
// is wrong and what would be right; nothing throws past these functions.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene.h"
#include "engine/status.h"

namespace penumbra {

/// The one format version this build reads.
inline constexpr std::string_view kSceneFormat = "penumbra/1";

/// A change to a scene's JSON made before it is read, as the command line's
/// `--set camera.fov_y=30` says it: the key by its dotted path (array entries
/// by index, "objects.0.material"), the value as JSON text, or as a string
/// when it is not JSON ("render.integrator=path"). Messages about the value
/// point at `origin`.
struct SceneOverride {
  std::string path;
  std::string value;
  std::string origin;  // "--set camera.fov_y=30"
};

/// "camera.fov_y=30" as a SceneOverride; an Error when there is no '=' or no key.
Result<SceneOverride> parseSceneOverride(std::string_view assignment, std::string origin);

/// Reads and parses a scene file, applying `overrides` in order; warnings go
/// to `diagnostics`.
Result<Scene> loadScene(const std::filesystem::path& file, Diagnostics& diagnostics,
                        const std::vector<SceneOverride>& overrides = {});

/// Parses scene JSON held in memory. Messages name `nameForMessages`, and
/// relative mesh paths resolve against its folder.
Result<Scene> parseScene(std::string_view json, const std::filesystem::path& nameForMessages,
                         Diagnostics& diagnostics, const std::vector<SceneOverride>& overrides = {});

}  // namespace penumbra
