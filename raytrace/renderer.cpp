#include "raytrace/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <new>
#include <string>

#include "engine/progress.h"
#include "raytrace/area_lights.h"
#include "raytrace/embree_scene.h"
#include "raytrace/film.h"
#include "raytrace/filter.h"
#include "raytrace/integrator.h"
#include "raytrace/render_checks.h"

namespace penumbra {

namespace {

/// 16 x 16 pixels: 16 packets of 4 x 4, a thousand tiles at 512 x 512, enough
/// for TBB to balance a few dozen threads over uneven scenes.
constexpr int kTileSize = 16;

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// What each TBB thread keeps between the tiles it renders.
struct ThreadState {
  TileBuffer buffer;
  RayCounters rays;
  std::uint64_t rejectedSamples = 0;
};

Result<RenderOutput> renderChecked(const Scene& scene, const RenderOptions& options) {
  const RenderSettings& settings = options.settings;
  if (Status s = checkRenderSettings(scene, settings); !s) return Error{s.message()};
  Result<Filter> filter = Filter::make(settings.filter, settings.filterRadius);
  if (!filter) return filter.error();
  Result<std::unique_ptr<Integrator>> made =
      options.integratorFactory ? options.integratorFactory(settings.integrator) : makeIntegrator(settings.integrator);
  if (!made) return made.error();
  Integrator& integrator = *made.value();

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
    context.showProgress = options.showProgress;
    if (Status s = integrator.prepare(context, stats); !s) {
      failure = s;
      return;
    }

    Film film(scene.camera.width, scene.camera.height);
    const std::vector<TileRect> tiles = film.tiles(kTileSize);
    Progress progress("render", tiles.size(), "tiles", options.showProgress);
    tbb::enumerable_thread_specific<ThreadState> perThread;
    const Clock::time_point renderStart = Clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles.size(), 1), [&](const tbb::blocked_range<std::size_t>& range) {
      ThreadState& state = perThread.local();
      for (std::size_t t = range.begin(); t != range.end(); ++t) {
        state.buffer.reset(tiles[t]);
        integrator.renderTile(TileContext{&context, tiles[t]}, state.buffer);
        film.writeTile(state.buffer.film);
        state.rays += state.buffer.rays;
        state.rejectedSamples += state.buffer.film.rejectedSamples();
        progress.advance();
      }
    });
    const double renderSeconds = secondsSince(renderStart);
    progress.finish();

    RayCounters rays;
    std::uint64_t rejected = 0;
    for (const ThreadState& s : perThread) {
      rays += s.rays;
      rejected += s.rejectedSamples;
    }
    stats.set("render.integrator", std::string(integrator.name()));
    stats.set("render.filter", std::string(filterName(settings.filter)));
    stats.set("render.seconds", renderSeconds);
    stats.set("render.spp", std::int64_t(context.samplesPerPixel));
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
    stats.set("image.width", std::int64_t(scene.camera.width));
    stats.set("image.height", std::int64_t(scene.camera.height));
    stats.set("threads", std::int64_t(threads));
    out.image = film.takeImage();
  });
  if (!failure) return Error{failure.message()};
  return Result<RenderOutput>(std::move(out));
}

}  // namespace

Result<RenderOutput> render(const Scene& scene, const RenderOptions& options) {
  // Nothing may escape the library: TBB hands a task's exception to the
  // thread that waits for it, which is this one.
  try {
    return renderChecked(scene, options);
  } catch (const std::bad_alloc&) {
    return Error{"out of memory while rendering"};
  } catch (const std::exception& e) {
    return Error{std::string("rendering failed: ") + e.what()};
  } catch (...) {
    return Error{"rendering failed with an unknown exception"};
  }
}

}  // namespace penumbra
