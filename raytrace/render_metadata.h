#pragma once
// What a rendered image records about how it was made: every setting that
// shaped it, the camera, and whether it is complete. The CLI adds what only
// it knows (its command line, the scene file's hash).
#include "engine/image_io.h"
#include "engine/scene.h"
#include "raytrace/renderer.h"

namespace penumbra {

ImageMetadata renderMetadata(const Scene& scene, const RenderOptions& options, const RenderOutput& output);

/// The camera-to-world matrix of a camera, row-major (columns: right, up,
/// back, eye; the camera looks down its -z).
std::array<float, 16> cameraToWorld(const Camera& camera);

}  // namespace penumbra
