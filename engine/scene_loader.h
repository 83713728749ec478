#pragma once
// Scene files (format "penumbra/1", described in docs/scene-format.md) to
// engine::Scene. The file's scene graph is resolved here: group transforms
// are composed into each leaf, quads and polygons land in world space, a mesh
// file used by several objects is stored once and instanced, and a mesh used
// once has its transform baked in. Every rejection names file:line:col, what
// is wrong and what would be right; nothing throws past these functions.
#include <filesystem>
#include <string_view>

#include "engine/diagnostics.h"
#include "engine/scene.h"
#include "engine/status.h"

namespace penumbra {

/// The one format version this build reads.
inline constexpr std::string_view kSceneFormat = "penumbra/1";

/// Reads and parses a scene file; warnings go to `diagnostics`.
Result<Scene> loadScene(const std::filesystem::path& file, Diagnostics& diagnostics);

/// Parses scene JSON held in memory. Messages name `nameForMessages`, and
/// relative mesh paths resolve against its folder.
Result<Scene> parseScene(std::string_view json, const std::filesystem::path& nameForMessages,
                         Diagnostics& diagnostics);

}  // namespace penumbra
