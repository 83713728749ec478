#pragma once
// What an integrator is: something that turns the rays of a tile's pixels
// into radiance samples on the film. Integrators work a tile at a time so
// that they can trace in packets (4x4 pixel blocks) and keep per-tile state on
// the stack; implementations live in their own files (raycast.cpp, ...).
//
// The contract that keeps renders reproducible: every random number of pixel
// sample s of pixel (x, y) comes from its PixelSampler (raytrace/pixel_sampler.h:
// sampler, seed, y * width + x, s, samplesPerPixel), whose first two
// 2D draws are the camera's (raytrace/camera_sample.h), or from that
// sampler's PCG stream; and each pixel's samples are added to the tile in
// order of s.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/camera.h"
#include "engine/cancel.h"
#include "engine/scene.h"
#include "engine/stats.h"
#include "engine/status.h"
#include "raytrace/film.h"

namespace penumbra {

class EmbreeScene;
class AreaLights;
class Filter;
struct SurfaceHit;

/// Diffuse light that reaches a surface from other surfaces rather than
/// straight from the lights: the two-pass hybrid's first pass (a radiosity
/// solution, radiosity/render_integrators.h) supplies it, and the Whitted
/// tracer adds it in place of its constant ambient term.
class IndirectDiffuse {
 public:
  virtual ~IndirectDiffuse() = default;
  /// Indirect irradiance at the hit over pi (W sr^-1 m^-2): times the diffuse
  /// reflectance it is the outgoing radiance, as the ambient radiance is.
  virtual Rgb incidentRadiance(const SurfaceHit& hit) const = 0;
};

/// Everything a render shares across its tiles; read-only while tiles run.
struct RenderContext {
  const Scene* scene;
  const EmbreeScene* embree;
  const AreaLights* areaLights;
  const CameraFrame* camera;
  const Filter* filter;
  RenderSettings settings;
  std::uint32_t samplesPerPixel;  // settings.spp rounded up to a square
  SamplerKind sampler = SamplerKind::Stratified;  // samplerOf(settings)
  /// Set by the hybrid integrator for the Whitted tracer it wraps; null otherwise.
  const IndirectDiffuse* indirectDiffuse = nullptr;
  /// RenderOptions::showProgress, for integrators whose prepare() is long
  /// work of its own (radiosity's solve) to show progress as the tiles do.
  bool showProgress = false;
  /// RenderOptions::cancel, for integrators whose prepare() is long (a radiosity solve stops at it).
  const CancelToken* cancel = nullptr;
};

struct TileContext {
  const RenderContext* render;
  TileRect rect;
  /// The pixel samples [sampleBegin, sampleEnd) of render->samplesPerPixel to
  /// add: a render in sample passes hands each tile its ranges in order.
  std::uint32_t sampleBegin = 0;
  std::uint32_t sampleEnd = 0;
};

/// Rays an integrator traced, by purpose; summed over tiles for the stats.
struct RayCounters {
  std::uint64_t primary = 0;    // camera rays
  std::uint64_t shadow = 0;     // visibility rays towards lights
  std::uint64_t secondary = 0;  // reflection, refraction and path rays
  // The Whitted integrator's ray trees, summed per pixel over its samples.
  std::uint64_t treePixels = 0;        // pixels whose trees were counted
  std::uint64_t treeNodes = 0;         // hits and misses of every ray in the trees
  std::uint64_t treeMaxNodes = 0;      // the most nodes one pixel needed in one sample pass
  std::uint64_t cutByDepth = 0;        // branches not traced for --max-depth
  std::uint64_t cutByWeight = 0;       // branches not traced for --min-weight
  std::uint64_t adaptivePixels = 0;    // pixels that took extra samples (--adaptive)

  std::uint64_t total() const { return primary + shadow + secondary; }
  RayCounters& operator+=(const RayCounters& o) {
    primary += o.primary;
    shadow += o.shadow;
    secondary += o.secondary;
    treePixels += o.treePixels;
    treeNodes += o.treeNodes;
    treeMaxNodes = treeMaxNodes > o.treeMaxNodes ? treeMaxNodes : o.treeMaxNodes;
    cutByDepth += o.cutByDepth;
    cutByWeight += o.cutByWeight;
    adaptivePixels += o.adaptivePixels;
    return *this;
  }
};

/// What renderTile writes: the tile's film accumulators and its ray counts.
struct TileBuffer {
  FilmTile film;
  RayCounters rays;

  void reset(const TileRect& rect) {
    film.reset(rect);
    rays = RayCounters{};
  }
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual const char* name() const = 0;
  /// Work done once per render after the scene is built and before any tile
  /// (a radiosity solve, a photon pass); records its figures in stats.
  virtual Status prepare(const RenderContext& /*context*/, Stats& /*stats*/) { return {}; }
  /// Adds samples [tile.sampleBegin, tile.sampleEnd) of every pixel of the
  /// tile to `out`. Called from many threads at once on different tiles; must
  /// not throw.
  virtual void renderTile(const TileContext& tile, TileBuffer& out) const = 0;
  /// False when a pixel's samples depend on one another (adaptive sampling
  /// looks at all of the first round), so that the render must hand each tile
  /// all its samples at once.
  virtual bool rendersInSamplePasses(const RenderSettings& /*settings*/) const { return true; }
  /// False for integrators that shade every surface as diffuse and so show
  /// mirrors and glass as something else (raycast, the radiosity display).
  virtual bool tracesSpecular() const { return true; }
};

/// The integrators this build knows, by the names the CLI and scene files use.
std::vector<std::string> integratorNames();
/// The integrator called `name`; an unknown name gives an Error listing the known ones.
Result<std::unique_ptr<Integrator>> makeIntegrator(const std::string& name);

// The built-in integrators, each defined in its own file.
std::unique_ptr<Integrator> makeRaycastIntegrator();  // raycast.cpp
std::unique_ptr<Integrator> makeWhittedIntegrator();  // whitted.cpp
std::unique_ptr<Integrator> makePathIntegrator();     // path.cpp

}  // namespace penumbra
