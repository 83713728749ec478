#include "raytrace/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <new>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "engine/progress.h"
#include "engine/render_checks.h"
#include "engine/setting_names.h"
#include "engine/system_memory.h"
#include "raytrace/area_lights.h"
#include "raytrace/embree_scene.h"
#include "raytrace/film.h"
#include "raytrace/filter.h"
#include "raytrace/integrator.h"

namespace penumbra {

namespace {

/// 16 x 16 pixels: 16 packets of 4 x 4, a thousand tiles at 512 x 512, enough
/// for TBB to balance a few dozen threads over uneven scenes.
constexpr int kTileSize = 16;

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// Past this, the accumulators that passes keep for every tile at once would
/// crowd out the image itself; such renders take their samples in one pass.
constexpr std::size_t kMaxPassStateBytes = std::size_t(2) << 30;

/// What each TBB thread sums over the tiles it renders.
struct ThreadState {
  TileSums tile;  // reused tile after tile when the render is one pass
  RayCounters rays;
  std::uint64_t aovRays = 0;
  std::uint64_t rejectedSamples = 0;
};

std::size_t passStateBytes(const TileRect& window, AovSet aovs) {
  const std::size_t pixels = std::size_t(window.width()) * std::size_t(window.height());
  std::size_t perPixel = sizeof(DVec3) + sizeof(double);
  if (aovs.has(Aov::Variance)) perPixel += 2 * sizeof(DVec3) + sizeof(double);
  if (aovs.needsFirstHits()) perPixel += 2 * sizeof(DVec3) + 2 * sizeof(double) + sizeof(float);
  return pixels * perPixel;
}

/// The film, the output image and its layers are allocated for the whole
/// window before any tile is traced, so a window that cannot fit is refused
/// before the scene is built, with its size and what to change.
Status checkFilmFits(const TileRect& window, AovSet aovs) {
  const std::uint64_t pixels = std::uint64_t(window.width()) * std::uint64_t(window.height());
  std::uint64_t layerChannels = 0;
  for (const ImageLayer& layer : makeAovLayers(aovs, 0, 0)) layerChannels += layer.channels.size();
  const std::uint64_t perPixel = sizeof(DVec3) + sizeof(double) + sizeof(Rgb) + layerChannels * sizeof(float);
  const std::uint64_t bytes = pixels * perPixel + std::min<std::uint64_t>(passStateBytes(window, aovs), kMaxPassStateBytes);
  const std::optional<std::uint64_t> available = availableMemoryBytes();
  if (!available || bytes <= *available) return {};
  return Error{fmt::format("the {} x {} image needs about {} for its film and output ({} bytes a pixel with {} AOV "
                           "channels), more than the {} of memory available; render a smaller --resolution, or the "
                           "frame in parts with --crop X0,Y0,X1,Y1",
                           window.width(), window.height(), readableBytes(bytes), perPixel, layerChannels,
                           readableBytes(*available))};
}

/// Said once per render, so that a black or matte sphere is not taken for a bug.
void warnAboutIgnoredMaterials(const Scene& scene, const Integrator& integrator) {
  if (integrator.tracesSpecular()) return;
  const bool specular = std::any_of(scene.materials.begin(), scene.materials.end(),
                                    [](const Material& m) { return m.hasMirror() || m.hasTransmission(); });
  if (specular)
    spdlog::warn("the scene has mirror or glass materials, which the {} integrator shades as diffuse; use "
                 "--integrator whitted, hybrid or path to trace their reflections and refractions",
                 integrator.name());
}

Status checkCrop(const Camera& camera, const TileRect& crop) {
  if (crop.x0 < 0 || crop.y0 < 0 || crop.x1 > camera.width || crop.y1 > camera.height || crop.x0 >= crop.x1 ||
      crop.y0 >= crop.y1)
    return Error{"the crop window " + std::to_string(crop.x0) + "," + std::to_string(crop.y0) + "," +
                 std::to_string(crop.x1) + "," + std::to_string(crop.y1) + " is not a non-empty window of the " +
                 std::to_string(camera.width) + " x " + std::to_string(camera.height) +
                 " frame; give X0,Y0,X1,Y1 with 0 <= X0 < X1 <= width and 0 <= Y0 < Y1 <= height"};
  return {};
}

using Passes = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

/// The tiles' sums taken from a render stopped early, each checked to be of
/// this render's tiles and to end at one of its pass boundaries.
Result<std::vector<TileSums>> resumedSums(const RenderState& state, const TileRect& window,
                                          std::uint32_t samplesPerPixel, AovSet aovs,
                                          const std::vector<TileRect>& tiles, const Passes& passes) {
  const auto rect = [](const TileRect& r) { return fmt::format("{},{},{},{}", r.x0, r.y0, r.x1, r.y1); };
  if (passes.size() < 2)
    return Error{"this render takes all its samples at once (adaptive sampling, or a film too large to keep between "
                 "passes), so it cannot continue another"};
  if (state.window.x0 != window.x0 || state.window.y0 != window.y0 || state.window.x1 != window.x1 ||
      state.window.y1 != window.y1)
    return Error{fmt::format("the render to continue is of the window {}, this one of {}", rect(state.window), rect(window))};
  if (state.samplesPerPixel != samplesPerPixel)
    return Error{fmt::format("the render to continue takes {} samples per pixel, this one {}", state.samplesPerPixel,
                             samplesPerPixel)};
  if (!(state.aovs == aovs)) return Error{"the render to continue computes other AOVs than this one"};
  if (state.tiles.size() != tiles.size())
    return Error{fmt::format("the render to continue has {} tiles, this one {}", state.tiles.size(), tiles.size())};
  std::vector<TileSums> sums = state.tiles;
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    const TileRect& r = sums[t].buffer.film.rect();
    if (r.x0 != tiles[t].x0 || r.y0 != tiles[t].y0 || r.x1 != tiles[t].x1 || r.y1 != tiles[t].y1)
      return Error{fmt::format("tile {} of the render to continue is {}, this render's is {}", t, rect(r), rect(tiles[t]))};
    const std::uint32_t done = sums[t].samplesDone;
    const bool boundary =
        done == 0 || std::any_of(passes.begin(), passes.end(), [&](const auto& pass) { return pass.second == done; });
    if (!boundary)
      return Error{fmt::format("tile {} of the render to continue has {} samples, which ends none of its passes", t, done)};
  }
  return sums;
}

}  // namespace

void TileSums::reset(const TileRect& rect, AovSet aovs) {
  buffer.reset(rect);
  if (aovs.has(Aov::Variance)) buffer.film.keepMoments();
  aov.reset(rect, aovs);
  samplesDone = 0;
}

namespace {

Result<RenderOutput> renderChecked(const Scene& scene, const RenderOptions& options) {
  const RenderSettings& settings = options.settings;
  if (Status s = checkRenderSettings(scene, settings); !s) return s.error();
  if (options.crop)
    if (Status s = checkCrop(scene.camera, *options.crop); !s) return s.error();
  const TileRect window = options.crop ? *options.crop : TileRect{0, 0, scene.camera.width, scene.camera.height};
  if (Status s = checkFilmFits(window, options.aovs); !s) return s.error();
  Result<Filter> filter = Filter::make(settings.filter, settings.filterRadius);
  if (!filter) return filter.error();
  Result<std::unique_ptr<Integrator>> made =
      options.integratorFactory ? options.integratorFactory(settings.integrator) : makeIntegrator(settings.integrator);
  if (!made) return made.error();
  Integrator& integrator = *made.value();
  warnAboutIgnoredMaterials(scene, integrator);

  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  // The arena runs our tiles; the global limit also holds Embree's BVH build,
  // whose TBB tasks could otherwise spread beyond the arena.
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  tbb::task_arena arena(threads);

  RenderOutput out;
  Stats& stats = out.stats;
  Status failure;
  arena.execute([&] {
    const Clock::time_point buildStart = Clock::now();
    Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
    if (!built) {
      failure = built.error();
      return;
    }
    const EmbreeScene& embree = *built.value();
    const AreaLights areaLights = AreaLights::build(scene);
    const double buildSeconds = secondsSince(buildStart);
    const EmbreeMemory memory = embree.memory();
    stats.set("bvh.build_seconds", buildSeconds);
    stats.set("bvh.bytes", std::int64_t(memory.embreeBytes + memory.ownBytes));
    stats.set("bvh.embree_bytes", std::int64_t(memory.embreeBytes));
    stats.set("bvh.shared_scene_bytes", std::int64_t(memory.sharedBytes));
    stats.set("scene.triangles", std::int64_t(embree.uniqueTriangles()));
    stats.set("scene.instanced_triangles", std::int64_t(embree.instancedTriangles()));
    stats.set("scene.area_lights", std::int64_t(areaLights.size()));

    const CameraFrame camera(scene.camera);
    RenderContext context{&scene, &embree, &areaLights, &camera, &filter.value(), settings,
                          squareSampleCount(settings.spp)};
    context.sampler = samplerOf(settings);
    context.showProgress = options.showProgress;
    context.cancel = options.cancel;
    if (Status s = integrator.prepare(context, stats); !s) {
      failure = s;
      return;
    }

    Film film(window);
    out.image.layers = makeAovLayers(options.aovs, window.width(), window.height());
    const std::vector<TileRect> tiles = film.tiles(kTileSize);
    const bool inPasses =
        integrator.rendersInSamplePasses(settings) && passStateBytes(window, options.aovs) <= kMaxPassStateBytes;
    const std::vector<std::pair<std::uint32_t, std::uint32_t>> passes =
        inPasses ? samplePasses(context.samplesPerPixel)
                 : std::vector<std::pair<std::uint32_t, std::uint32_t>>{{0, context.samplesPerPixel}};
    // One pass needs no state beyond the tile in hand; several keep every tile's.
    std::vector<TileSums> tileStates(passes.size() > 1 ? tiles.size() : 0);
    std::uint32_t resumedFrom = 0;
    if (options.resume) {
      Result<std::vector<TileSums>> resumed = resumedSums(*options.resume, window, context.samplesPerPixel,
                                                          options.aovs, tiles, passes);
      if (!resumed) {
        failure = Error{"cannot continue the render: " + resumed.error().message};
        return;
      }
      tileStates = std::move(resumed.value());
      resumedFrom = context.samplesPerPixel;
      for (const TileSums& tile : tileStates) resumedFrom = std::min(resumedFrom, tile.samplesDone);
      // Tiles that have every sample take no pass below, so their pixels are written now.
      for (const TileSums& tile : tileStates) {
        film.writeTile(tile.buffer.film);
        tile.aov.writeTo(out.image.layers, window, tile.buffer.film);
      }
    }
    const std::uint64_t pixels = std::uint64_t(window.width()) * std::uint64_t(window.height());
    Progress progress("render", pixels * context.samplesPerPixel, "samples", options.showProgress);
    tbb::enumerable_thread_specific<ThreadState> perThread;
    const auto cancelled = [&] { return options.cancel && options.cancel->requested(); };
    std::uint64_t samplesResumed = 0;
    for (std::size_t t = 0; t < tileStates.size(); ++t)
      samplesResumed += std::uint64_t(tiles[t].width()) * std::uint64_t(tiles[t].height()) * tileStates[t].samplesDone;
    progress.advance(samplesResumed);
    std::atomic<std::uint64_t> samplesDone{samplesResumed};
    const Clock::time_point renderStart = Clock::now();
    for (const auto& [sampleBegin, sampleEnd] : passes) {
      std::atomic<std::size_t> tilesDone{0}, tilesRendered{0};
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles.size(), 1), [&](const tbb::blocked_range<std::size_t>& range) {
        ThreadState& thread = perThread.local();
        for (std::size_t t = range.begin(); t != range.end(); ++t) {
          TileSums& tile = tileStates.empty() ? thread.tile : tileStates[t];
          // A continued render's tile may have this pass already.
          if (!tileStates.empty() && tile.samplesDone >= sampleEnd) {
            tilesDone.fetch_add(1, std::memory_order_relaxed);
            continue;
          }
          if (cancelled()) return;
          if (tileStates.empty() || sampleBegin == 0) tile.reset(tiles[t], options.aovs);
          integrator.renderTile(TileContext{&context, tiles[t], sampleBegin, sampleEnd}, tile.buffer);
          thread.aovRays += tile.aov.addSamples(context, sampleBegin, sampleEnd);
          tile.samplesDone = sampleEnd;
          film.writeTile(tile.buffer.film);
          tile.aov.writeTo(out.image.layers, window, tile.buffer.film);
          thread.rays += tile.buffer.rays;
          tile.buffer.rays = RayCounters{};
          if (tileStates.empty()) thread.rejectedSamples += tile.buffer.film.rejectedSamples();
          const std::uint64_t samples =
              std::uint64_t(tiles[t].width()) * std::uint64_t(tiles[t].height()) * (sampleEnd - sampleBegin);
          progress.advance(samples);
          if (options.onProgress)
            options.onProgress(samplesDone.fetch_add(samples) + samples, pixels * context.samplesPerPixel);
          tilesDone.fetch_add(1, std::memory_order_relaxed);
          tilesRendered.fetch_add(1, std::memory_order_relaxed);
        }
      });
      if (tilesDone.load() < tiles.size()) {
        out.completion = Completion::Cancelled;
        out.samplesMost = sampleEnd;
        break;
      }
      out.samplesAll = out.samplesMost = sampleEnd;
      // A pass that a continued render had whole took no time of this one's.
      if (options.timeLimitSeconds > 0.0 && sampleEnd < context.samplesPerPixel && tilesRendered.load() > 0 &&
          secondsSince(renderStart) >= options.timeLimitSeconds) {
        out.completion = Completion::TimeLimit;
        break;
      }
    }
    if (!tileStates.empty())
      for (const TileSums& tile : tileStates) out.samplesMost = std::max(out.samplesMost, tile.samplesDone);
    const double renderSeconds = secondsSince(renderStart);
    progress.finish();

    RayCounters rays;
    std::uint64_t aovRays = 0, rejected = 0;
    for (const ThreadState& s : perThread) {
      rays += s.rays;
      aovRays += s.aovRays;
      rejected += s.rejectedSamples;
    }
    for (const TileSums& tile : tileStates) rejected += tile.buffer.film.rejectedSamples();
    stats.set("render.integrator", std::string(integrator.name()));
    stats.set("render.filter", std::string(settingName(settings.filter)));
    stats.set("render.seconds", renderSeconds);
    stats.set("render.spp", std::int64_t(context.samplesPerPixel));
    stats.set("render.passes", std::int64_t(passes.size()));
    stats.set("render.samples_done", std::int64_t(out.samplesAll));
    if (options.resume) stats.set("render.resumed_from", std::int64_t(resumedFrom));
    if (out.partial()) stats.set("render.partial", std::string(out.completion == Completion::Cancelled ? "cancelled" : "time limit"));
    if (aovRays > 0) stats.set("rays.aov", std::int64_t(aovRays));
    stats.set("render.rejected_samples", std::int64_t(rejected));
    stats.set("rays.primary", std::int64_t(rays.primary));
    stats.set("rays.shadow", std::int64_t(rays.shadow));
    stats.set("rays.secondary", std::int64_t(rays.secondary));
    stats.set("rays.total", std::int64_t(rays.total()));
    stats.set("rays.mrays_per_second", renderSeconds > 0.0 ? double(rays.total()) / renderSeconds * 1e-6 : 0.0);
    stats.set("rays.invalid", std::int64_t(embree.invalidRays()));
    if (rays.treePixels > 0) {
      stats.set("ray_tree.nodes_per_pixel_mean", double(rays.treeNodes) / double(rays.treePixels));
      stats.set("ray_tree.nodes_per_pixel_max", std::int64_t(rays.treeMaxNodes));
      stats.set("ray_tree.cut_by_depth", std::int64_t(rays.cutByDepth));
      stats.set("ray_tree.cut_by_weight", std::int64_t(rays.cutByWeight));
      stats.set("render.adaptive_pixels", std::int64_t(rays.adaptivePixels));
    }
    stats.set("image.width", std::int64_t(window.width()));
    stats.set("image.height", std::int64_t(window.height()));
    stats.set("threads", std::int64_t(threads));
    std::vector<ImageLayer> layers = std::move(out.image.layers);
    out.image = film.takeImage();
    out.image.layers = std::move(layers);
    if (options.keepState && out.partial() && !tileStates.empty()) {
      // Tiles a cancellation kept from their first pass have empty sums, but of their own rectangle.
      for (std::size_t t = 0; t < tiles.size(); ++t)
        if (tileStates[t].samplesDone == 0) tileStates[t].reset(tiles[t], options.aovs);
      out.state = RenderState{window, context.samplesPerPixel, options.aovs, std::move(tileStates)};
    }
  });
  if (!failure) return failure.error();
  return Result<RenderOutput>(std::move(out));
}

}  // namespace

Result<RenderOutput> render(const Scene& scene, const RenderOptions& options) {
  // Nothing may escape the library: TBB hands a task's exception to the
  // thread that waits for it, which is this one.
  try {
    return renderChecked(scene, options);
  } catch (const std::bad_alloc&) {
    return Error{"out of memory while rendering (the scene's BVH, textures and meshes, and the film); close other "
                 "programs, or render a smaller --resolution or the frame in parts with --crop"};
  } catch (const std::exception& e) {
    return Error{std::string("rendering failed: ") + e.what()};
  } catch (...) {
    return Error{"rendering failed with an unknown exception"};
  }
}

}  // namespace penumbra
