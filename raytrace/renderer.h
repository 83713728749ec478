#pragma once
// The ray tracer's entry point: a Scene in, an image and the run's figures
// out. The CLI and embedding programs call only this.
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>
#include <string>

#include "engine/cancel.h"
#include "engine/completion.h"
#include "engine/image.h"
#include "engine/sample_passes.h"
#include "engine/scene.h"
#include "engine/settings.h"
#include "engine/stats.h"
#include "engine/status.h"
#include "raytrace/aov.h"
#include "raytrace/film.h"
#include "raytrace/integrator.h"

namespace penumbra {

/// One tile's sums between sample passes.
struct TileSums {
  TileBuffer buffer;  // the film's sums; its ray counts are zero between tiles
  AovTile aov;
  /// Samples [0, samplesDone) of every pixel of the tile are in the sums: a
  /// pass boundary (samplePasses), the same for every tile unless a
  /// cancelled pass stopped half-way.
  std::uint32_t samplesDone = 0;

  /// Empty sums of the rectangle, with what `aovs` needs kept.
  void reset(const TileRect& rect, AovSet aovs);
};

/// The sums of a render stopped before its last pass, from which another
/// render of the same scene and settings continues (RenderOptions::resume) to
/// the image it would have made uninterrupted; raytrace/checkpoint.h keeps it
/// in a file.
struct RenderState {
  TileRect window;
  std::uint32_t samplesPerPixel = 0;  // the stratified count the render takes (squareSampleCount)
  AovSet aovs;
  std::vector<TileSums> tiles;  // in the order of Film::tiles
};

/// Makes the integrator called `name`. Layers above raytrace (radiosity's
/// `radiosity` and `hybrid`) hand one to render() that knows more names.
using IntegratorFactory = std::function<Result<std::unique_ptr<Integrator>>(const std::string& name)>;

struct RenderOptions {
  RenderSettings settings;  // usually the scene's, with command-line overrides applied
  int threads = 0;          // 0 = all cores
  bool showProgress = true;  // a progress bar on stderr when it is a terminal
  /// Empty: raytrace's own makeIntegrator (raytrace/integrator.h).
  IntegratorFactory integratorFactory;
  /// A window [x0, x1) x [y0, y1) of the camera's full frame to render; the
  /// image is the window, equal bit for bit to that part of the full frame.
  /// Empty: the full frame.
  std::optional<TileRect> crop;
  /// Layers to compute beside the image (raytrace/aov.h).
  AovSet aovs;
  /// Stop at the end of the sample pass that reaches this many seconds of
  /// rendering (0: no limit); the image then holds the passes done.
  double timeLimitSeconds = 0.0;
  /// Set from elsewhere to stop at the next tile; the image holds what is done.
  const CancelToken* cancel = nullptr;
  /// Called from the worker threads after each tile with the samples done
  /// and the samples asked for over the window; it must be thread-safe and quick.
  std::function<void(std::uint64_t done, std::uint64_t total)> onProgress;
  /// When the render stops early, hand back its sums in RenderOutput::state,
  /// so that it can be continued.
  bool keepState = false;
  /// Continue this render's sums rather than start from none: the tiles take
  /// only the passes they lack. It must be of the same window, samples per
  /// pixel and AOVs (checked), and of the same scene and settings (the
  /// caller's to check: raytrace/checkpoint.h).
  const RenderState* resume = nullptr;
};

struct RenderOutput {
  Image image;  // linear radiance over the window, with the AOV layers asked for
  Stats stats;  // bvh.*, scene.*, render.*, rays.*, image.*, threads
  Completion completion = Completion::Complete;
  /// Samples every pixel has; some pixels may have up to samplesMost when a
  /// cancelled pass stopped half-way.
  std::uint32_t samplesAll = 0;
  std::uint32_t samplesMost = 0;
  /// With RenderOptions::keepState, when partial: what a later render
  /// continues from. Absent where the render took every sample of a tile at
  /// once (adaptive sampling, or a film too large to keep between passes).
  std::optional<RenderState> state;
  bool partial() const { return completion != Completion::Complete; }
};


/// Renders the scene's camera view with options.settings.integrator. The
/// same scene, settings and seed give a bit-identical image for any number of
/// threads, any crop and any split into passes. Never throws; every failure
/// is an Error with one message.
Result<RenderOutput> render(const Scene& scene, const RenderOptions& options);

}  // namespace penumbra
