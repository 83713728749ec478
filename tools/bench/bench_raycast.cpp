// Ray casting without shading: the engine's path (camera rays of 4x4 pixel
// blocks through EmbreeScene::intersect16) against bare Embree loops written
// directly on rtcIntersect1 and rtcIntersect16 over the same RTCScene and the
// same rays. Every variant makes its camera rays the same way
// (CameraFrame::generate at pixel centres), so the difference is the
// wrapper's cost alone. Two scenes: the Cornell box (polygons, 512 x 512) and
// a height field of about a million triangles.
//
// Memory: bytes per triangle of the million-triangle scene as the engine
// holds it (Embree's allocations seen by its memory monitor, plus our buffers,
// plus the Scene arrays Embree reads in place) against a bare Embree build of
// the same arrays (BVH bytes from a memory monitor plus vertex and index
// buffers). Targets from the issue: engine >= 0.9 x the faster bare loop,
// memory <= 1.5 x.
//
//   bench_raycast [--threads=N] [Google Benchmark flags]
//   e.g. bench_raycast --threads=2 --benchmark_repetitions=7 --benchmark_enable_random_interleaving=true
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/camera.h"
#include "engine/scene.h"
#include "raytrace/embree_scene.h"
#include "tools/bench/height_field.h"

namespace penumbra {
namespace {

int gThreads = 0;  // 0: all cores

// ---- scenes ---------------------------------------------------------------

void quad(Scene& s, Vec3 a, Vec3 b, Vec3 c, Vec3 d, MaterialId m) { s.polygons.push_back({{a, b, c, d}, m, "quad"}); }

/// The classic Cornell box (Goral et al.; the measured data from Cornell's site).
Scene cornellBox() {
  Scene s;
  Material white, red, green, lamp;
  white.diffuse = Rgb(0.73f);
  red.diffuse = Rgb(0.63f, 0.06f, 0.05f);
  green.diffuse = Rgb(0.14f, 0.45f, 0.09f);
  lamp.emission = Rgb(17, 12, 4);
  const MaterialId w = s.addMaterial("white", white), r = s.addMaterial("red", red), g = s.addMaterial("green", green),
                   l = s.addMaterial("lamp", lamp);
  quad(s, {552.8f, 0, 0}, {0, 0, 0}, {0, 0, 559.2f}, {549.6f, 0, 559.2f}, w);                       // floor
  quad(s, {343, 548.7f, 227}, {343, 548.7f, 332}, {213, 548.7f, 332}, {213, 548.7f, 227}, l);        // light
  quad(s, {556, 548.8f, 0}, {556, 548.8f, 559.2f}, {0, 548.8f, 559.2f}, {0, 548.8f, 0}, w);          // ceiling
  quad(s, {549.6f, 0, 559.2f}, {0, 0, 559.2f}, {0, 548.8f, 559.2f}, {556, 548.8f, 559.2f}, w);       // back
  quad(s, {0, 0, 559.2f}, {0, 0, 0}, {0, 548.8f, 0}, {0, 548.8f, 559.2f}, g);                        // right
  quad(s, {552.8f, 0, 0}, {549.6f, 0, 559.2f}, {556, 548.8f, 559.2f}, {556, 548.8f, 0}, r);          // left
  quad(s, {130, 165, 65}, {82, 165, 225}, {240, 165, 272}, {290, 165, 114}, w);                      // short block
  quad(s, {290, 0, 114}, {290, 165, 114}, {240, 165, 272}, {240, 0, 272}, w);
  quad(s, {130, 0, 65}, {130, 165, 65}, {290, 165, 114}, {290, 0, 114}, w);
  quad(s, {82, 0, 225}, {82, 165, 225}, {130, 165, 65}, {130, 0, 65}, w);
  quad(s, {240, 0, 272}, {240, 165, 272}, {82, 165, 225}, {82, 0, 225}, w);
  quad(s, {423, 330, 247}, {265, 330, 296}, {314, 330, 456}, {472, 330, 406}, w);                    // tall block
  quad(s, {423, 0, 247}, {423, 330, 247}, {472, 330, 406}, {472, 0, 406}, w);
  quad(s, {472, 0, 406}, {472, 330, 406}, {314, 330, 456}, {314, 0, 456}, w);
  quad(s, {314, 0, 456}, {314, 330, 456}, {265, 330, 296}, {265, 0, 296}, w);
  quad(s, {265, 0, 296}, {265, 330, 296}, {423, 330, 247}, {423, 0, 247}, w);
  s.camera.eye = {278, 273, -800};
  s.camera.lookAt = {278, 273, 0};
  s.camera.fovY = radians(39.3f);
  s.camera.width = s.camera.height = 512;
  return s;
}

/// A bumpy height field of 2 n^2 triangles facing the camera, filling its view.
Scene heightField(int n) {
  Scene s;
  Material white;
  white.diffuse = Rgb(0.5f);
  const MaterialId w = s.addMaterial("white", white);
  s.meshes.push_back(bench::bumpyHeightField(n));
  s.meshInstances.push_back({0, Transform{}, w, "terrain"});
  s.camera.eye = {0, 0, 0};
  s.camera.lookAt = {0, 0, -1};
  s.camera.fovY = radians(45.0f);
  s.camera.width = s.camera.height = 512;
  return s;
}

// ---- the bare Embree build, for the memory comparison ----------------------

struct BareBuild {
  std::atomic<std::int64_t> bytes{0}, peak{0};
  std::size_t bufferBytes = 0;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  static bool monitor(void* user, ssize_t n, bool) {
    auto* self = static_cast<BareBuild*>(user);
    const std::int64_t now = self->bytes.fetch_add(n) + n;
    std::int64_t p = self->peak.load();
    while (now > p && !self->peak.compare_exchange_weak(p, now)) {
    }
    return true;
  }
  explicit BareBuild(const TriangleMesh& mesh) {
    device = rtcNewDevice(nullptr);
    rtcSetDeviceMemoryMonitorFunction(device, &monitor, this);
    scene = rtcNewScene(device);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.positions.data(), 0, sizeof(Vec3),
                               mesh.vertexCount());
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.indices.data(), 0,
                               3 * sizeof(std::uint32_t), mesh.triangleCount());
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
    bufferBytes = mesh.positions.size() * sizeof(Vec3) + mesh.indices.size() * sizeof(std::uint32_t);
  }
  ~BareBuild() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
};

// ---- the fixtures ----------------------------------------------------------

struct Fixture {
  Scene scene;
  std::unique_ptr<EmbreeScene> embree;
  std::unique_ptr<CameraFrame> camera;
  std::uint64_t expectedHits = 0;
};

tbb::task_arena& arena() {
  static tbb::task_arena a(gThreads > 0 ? gThreads : tbb::info::default_concurrency());
  return a;
}

/// Runs body(bx, by) over every 4x4 block, rows of blocks spread over the arena's threads.
template <class Body>
void forEachBlock(const Camera& c, const Body& body) {
  arena().execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, (c.height + 3) / 4), [&](const tbb::blocked_range<int>& rows) {
      for (int r = rows.begin(); r != rows.end(); ++r)
        for (int bx = 0; bx < c.width; bx += 4) body(bx, 4 * r);
    });
  });
}

/// The hits over the camera's 4x4 blocks, hitsOfBlock(bx, by) tracing each.
template <class HitsOfBlock>
std::uint64_t countHits(const Fixture& f, const HitsOfBlock& hitsOfBlock) {
  std::atomic<std::uint64_t> hits{0};
  forEachBlock(f.scene.camera, [&](int bx, int by) { hits.fetch_add(hitsOfBlock(bx, by), std::memory_order_relaxed); });
  return hits.load();
}

std::uint64_t traceEngine(const Fixture& f) {
  const Camera& c = f.scene.camera;
  return countHits(f, [&](int bx, int by) {
    Ray rays[16];
    bool active[16];
    for (int i = 0; i < 16; ++i) {
      const int x = bx + (i & 3), y = by + (i >> 2);
      active[i] = x < c.width && y < c.height;
      rays[i] = f.camera->generate(float(x) + 0.5f, float(y) + 0.5f);
    }
    RayHit out[16];
    f.embree->intersect16(rays, active, out, Coherence::Coherent);
    std::uint64_t n = 0;
    for (const RayHit& h : out) n += h.hit() ? 1 : 0;
    return n;
  });
}

std::uint64_t traceBare1(const Fixture& f) {
  const Camera& c = f.scene.camera;
  RTCScene scene = f.embree->rtcScene();
  return countHits(f, [&](int bx, int by) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    std::uint64_t n = 0;
    for (int i = 0; i < 16; ++i) {
      const int x = bx + (i & 3), y = by + (i >> 2);
      if (x >= c.width || y >= c.height) continue;
      const Ray r = f.camera->generate(float(x) + 0.5f, float(y) + 0.5f);
      RTCRayHit rh;
      rh.ray.org_x = r.origin.x, rh.ray.org_y = r.origin.y, rh.ray.org_z = r.origin.z, rh.ray.tnear = r.tMin;
      rh.ray.dir_x = r.direction.x, rh.ray.dir_y = r.direction.y, rh.ray.dir_z = r.direction.z;
      rh.ray.time = 0.0f, rh.ray.tfar = r.tMax, rh.ray.mask = ~0u, rh.ray.id = 0, rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &context, &rh);
      n += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? 1 : 0;
    }
    return n;
  });
}

std::uint64_t traceBare16(const Fixture& f) {
  const Camera& c = f.scene.camera;
  RTCScene scene = f.embree->rtcScene();
  return countHits(f, [&](int bx, int by) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) int valid[16];
    alignas(64) RTCRayHit16 rh;
    for (int i = 0; i < 16; ++i) {
      const int x = bx + (i & 3), y = by + (i >> 2);
      valid[i] = x < c.width && y < c.height ? -1 : 0;
      const Ray r = f.camera->generate(float(x) + 0.5f, float(y) + 0.5f);
      rh.ray.org_x[i] = r.origin.x, rh.ray.org_y[i] = r.origin.y, rh.ray.org_z[i] = r.origin.z;
      rh.ray.tnear[i] = r.tMin;
      rh.ray.dir_x[i] = r.direction.x, rh.ray.dir_y[i] = r.direction.y, rh.ray.dir_z[i] = r.direction.z;
      rh.ray.time[i] = 0.0f, rh.ray.tfar[i] = r.tMax, rh.ray.mask[i] = ~0u, rh.ray.id[i] = 0, rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene, &context, &rh);
    std::uint64_t n = 0;
    for (int i = 0; i < 16; ++i) n += valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? 1 : 0;
    return n;
  });
}

Fixture& fixture(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Fixture>> fixtures;
  std::unique_ptr<Fixture>& f = fixtures[name];
  if (!f) {
    f = std::make_unique<Fixture>();
    f->scene = name == "cornell" ? cornellBox() : heightField(708);
    arena().execute([&] {
      Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(f->scene);
      if (!built) {
        std::fprintf(stderr, "bench_raycast: %s\n", built.error().message.c_str());
        std::exit(1);
      }
      f->embree = std::move(built).value();
    });
    f->camera = std::make_unique<CameraFrame>(f->scene.camera);
    // The three loops must agree on what they hit before their speeds mean anything.
    f->expectedHits = traceBare1(*f);
    if (traceEngine(*f) != f->expectedHits || traceBare16(*f) != f->expectedHits) {
      std::fprintf(stderr, "bench_raycast: the loops disagree on the hits of scene %s\n", name.c_str());
      std::exit(1);
    }
  }
  return *f;
}

using TraceFn = std::uint64_t (*)(const Fixture&);

void runTrace(benchmark::State& state, const std::string& sceneName, TraceFn trace) {
  const Fixture& f = fixture(sceneName);
  const double rays = double(f.scene.camera.width) * double(f.scene.camera.height);
  for (auto _ : state) benchmark::DoNotOptimize(trace(f));
  state.counters["Mrays/s"] = benchmark::Counter(rays * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["hit%"] = 100.0 * double(f.expectedHits) / rays;
  state.counters["triangles"] = double(f.embree->instancedTriangles());
}

// ---- the summary: ratios and memory, as the table in bench/raycast.md -----

/// Collects every repetition's Mrays/s and prints, per scene, the best and
/// the median of each variant: on a shared machine the best run is the one
/// least disturbed by other work, the median shows the spread.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      auto it = r.counters.find("Mrays/s");
      if (it != r.counters.end()) mrays_[r.benchmark_name()].push_back(it->second.value);
    }
  }
  void summarise() const {
    std::printf("\n| scene | statistic | engine intersect16 Mrays/s | bare rtcIntersect1 Mrays/s | "
                "bare rtcIntersect16 Mrays/s | engine / fastest bare |\n");
    std::printf("| --- | --- | ---: | ---: | ---: | ---: |\n");
    for (const char* scene : {"cornell", "mesh1M"}) {
      for (bool best : {true, false}) {
        const double e = find(scene, "engine16", best), b1 = find(scene, "bare1", best),
                     b16 = find(scene, "bare16", best);
        std::printf("| %s | %s | %.2f | %.2f | %.2f | %.3f |\n", scene, best ? "best" : "median", e, b1, b16,
                    e / std::max(b1, b16));
      }
    }
  }

 private:
  double find(const std::string& scene, const std::string& variant, bool best) const {
    for (const auto& [name, values] : mrays_) {
      if (name.rfind("raycast/" + scene + "/" + variant, 0) != 0 || values.empty()) continue;
      std::vector<double> v = values;
      std::sort(v.begin(), v.end());
      return best ? v.back() : v[v.size() / 2];
    }
    return 0.0;
  }
  std::map<std::string, std::vector<double>> mrays_;
};

void memorySummary() {
  Fixture& f = fixture("mesh1M");
  const double triangles = double(f.scene.meshes[0].triangleCount());
  const EmbreeMemory m = f.embree->memory();
  std::unique_ptr<BareBuild> bare;
  arena().execute([&] { bare = std::make_unique<BareBuild>(f.scene.meshes[0]); });
  const double enginePeak = double(m.embreePeakBytes + m.ownBytes + m.sharedBytes);
  const double engineHeld = double(m.total());
  const double barePeak = double(bare->peak.load()) + double(bare->bufferBytes);
  const double bareHeld = double(bare->bytes.load()) + double(bare->bufferBytes);
  std::printf("\n| memory, %.0f triangles | engine bytes/triangle | bare Embree bytes/triangle | engine / bare |\n", triangles);
  std::printf("| --- | ---: | ---: | ---: |\n");
  std::printf("| peak (during the build) | %.1f | %.1f | %.3f |\n", enginePeak / triangles, barePeak / triangles,
              enginePeak / barePeak);
  std::printf("| held after the build | %.1f | %.1f | %.3f |\n", engineHeld / triangles, bareHeld / triangles,
              engineHeld / bareHeld);
  std::printf("\n(engine: Embree %zu B + ours %zu B + Scene arrays read in place %zu B; bare: BVH %lld B + buffers %zu B)\n",
              m.embreeBytes, m.ownBytes, m.sharedBytes, static_cast<long long>(bare->bytes.load()), bare->bufferBytes);
}

}  // namespace
}  // namespace penumbra

int main(int argc, char** argv) {
  using namespace penumbra;
  // --threads=N is ours; everything else goes to Google Benchmark.
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--threads=", 10) == 0) gThreads = std::atoi(argv[i] + 10);
    else args.push_back(argv[i]);
  }
  int count = int(args.size());
  std::unique_ptr<tbb::global_control> limit;
  if (gThreads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, gThreads);

  for (const char* scene : {"cornell", "mesh1M"}) {
    const std::string s = scene;
    benchmark::RegisterBenchmark(("raycast/" + s + "/engine16").c_str(),
                                 [s](benchmark::State& st) { runTrace(st, s, &traceEngine); })
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("raycast/" + s + "/bare1").c_str(),
                                 [s](benchmark::State& st) { runTrace(st, s, &traceBare1); })
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("raycast/" + s + "/bare16").c_str(),
                                 [s](benchmark::State& st) { runTrace(st, s, &traceBare16); })
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nthreads: %d\n", gThreads > 0 ? gThreads : tbb::info::default_concurrency());
  reporter.summarise();
  memorySummary();
  benchmark::Shutdown();
  return 0;
}
