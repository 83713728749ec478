#pragma once
// The ray tracer's entry point: a Scene in, an image and the run's figures
// out. The CLI and embedding programs call only this.
#include <functional>
#include <memory>
#include <string>

#include "engine/image.h"
#include "engine/scene.h"
#include "engine/settings.h"
#include "engine/stats.h"
#include "engine/status.h"

namespace penumbra {

class Integrator;

/// Makes the integrator called `name`. Layers above raytrace (radiosity's
/// `radiosity` and `hybrid`) hand one to render() that knows more names.
using IntegratorFactory = std::function<Result<std::unique_ptr<Integrator>>(const std::string& name)>;

struct RenderOptions {
  RenderSettings settings;  // usually the scene's, with command-line overrides applied
  int threads = 0;          // 0 = all cores
  bool showProgress = true;  // a progress bar on stderr when it is a terminal
  /// Empty: raytrace's own makeIntegrator (raytrace/integrator.h).
  IntegratorFactory integratorFactory;
};

struct RenderOutput {
  Image image;  // linear radiance, camera.width x camera.height
  Stats stats;  // bvh.*, scene.*, render.*, rays.*, image.*, threads
};

/// Renders the scene's camera view with options.settings.integrator. The
/// same scene, settings and seed give a bit-identical image for any number of
/// threads. Never throws; every failure is an Error with one message.
Result<RenderOutput> render(const Scene& scene, const RenderOptions& options);

}  // namespace penumbra
