#pragma once
// Internal to the scene loader: one reader per section of the file. Each
// throws InputError at the offending value; scene_loader.cpp catches.
#include <filesystem>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene.h"
#include "engine/scene_loader_reader.h"

namespace penumbra::scene_detail {

void readCamera(const Node& node, Camera& camera);
void readRenderSettings(const Node& node, RenderSettings& settings);
void readRadiositySettings(const Node& node, RadiositySettings& settings);
void readLights(const Node& node, Lights& lights);
/// Adds the materials in file order; warns where reflectances sum above 1.
void readMaterials(const Node& node, Scene& scene, Diagnostics& diagnostics);

/// "transform": {translate, rotate, scale} as T * R * S, or {matrix}.
Transform readTransform(const Node& node);

/// Which materials some object uses, for the "never used" warning.
using MaterialUse = std::vector<bool>;

/// Reads the "objects" array into scene.polygons, shapes, meshes and
/// meshInstances, resolving groups, transforms and instancing.
void readObjects(const Node& node, Scene& scene, const std::filesystem::path& baseFolder, Diagnostics& diagnostics,
                 MaterialUse& used);

}  // namespace penumbra::scene_detail
