// One run on the device machine: validates the GPU traversal against Embree
// ray by ray and the device Jacobi against a double CPU Jacobi, times both
// against their baselines (Embree on this host's CPU; the card's copy
// bandwidth and cuBLAS SGEMM), the raycast form factors traced on the GPU
// against the CPU raycast method, the multi-GPU Jacobi split (forced on one
// device, and over real GPUs where there are several), and prints one table.
// Exit status 1 when any validation fails, 2 when there is no device.
// tools/gpu_validate.sh runs it.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>

#include "bench_table.h"
#include "cuda/bvh_build.h"
#include "cuda/device.h"
#include "cuda/jacobi.h"
#include "cuda/traverse.h"
#include "device_baselines.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader.h"
#include "radiosity_bench.h"
#include "raytrace/embree_scene.h"
#include "validation/hit_compare.h"
#include "validation/jacobi_reference.h"
#include "validation/ray_sets.h"
#include "validation/test_scenes.h"

namespace penumbra::cuda {
namespace {

using bench::allPassed;
using bench::row;
using bench::table;

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

struct EmbreeRun {
  std::vector<ReferenceHit> hits;
  std::vector<std::uint8_t> occluded;
  double mraysPerSecond = 0.0;
};

/// Embree on every core of this host, single-ray queries, best of three passes.
EmbreeRun traceEmbree(const EmbreeScene& embree, const TriangleSoup& soup, const std::vector<Ray>& rays, TraceQuery query) {
  EmbreeRun run;
  if (query == TraceQuery::Closest) run.hits.resize(rays.size());
  else run.occluded.resize(rays.size());
  double best = 1e30;
  for (int pass = 0; pass < 3; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 1024), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        if (query == TraceQuery::Closest) {
          RayHit h;
          run.hits[i] = embree.intersect(rays[i], h) ? ReferenceHit{h.t, soup.fromEmbree(h.geomId, h.primId, h.instId)}
                                                     : ReferenceHit{kInfinity, kNoReferenceHit};
        } else {
          run.occluded[i] = embree.occluded(rays[i]) ? 1 : 0;
        }
      }
    });
    best = std::min(best, seconds(start));
  }
  run.mraysPerSecond = double(rays.size()) / best * 1e-6;
  return run;
}

/// The three timed ray kinds of a scene: primary rays, and shadow and diffuse
/// rays from where Embree's primary hits landed (validation/ray_sets.h).
struct RayKinds {
  std::vector<Ray> primary, shadow, diffuse;
  std::vector<ReferenceHit> primaryHits;  // Embree's, which the shadow and diffuse rays start from
  static constexpr const char* kNames[3] = {"primary", "shadow", "diffuse"};
  static constexpr TraceQuery kQueries[3] = {TraceQuery::Closest, TraceQuery::Any, TraceQuery::Closest};
  const std::vector<Ray>& operator[](int k) const { return k == 0 ? primary : (k == 1 ? shadow : diffuse); }
};

constexpr std::uint64_t kShadowSeed = 2, kDiffuseSeed = 3;

RayKinds rayKinds(const Scene& scene, const TriangleSoup& soup, const EmbreeScene& embree, std::vector<Ray> primary) {
  const EmbreeRun reference = traceEmbree(embree, soup, primary, TraceQuery::Closest);
  RayKinds kinds;
  kinds.shadow = shadowRays(soup, primary, reference.hits, scene.bounds(), kShadowSeed);
  kinds.diffuse = diffuseRays(soup, primary, reference.hits, kDiffuseSeed);
  kinds.primary = std::move(primary);
  kinds.primaryHits = reference.hits;
  return kinds;
}

/// Mrays/s of the default persistent kernels on each kind.
std::array<double, 3> timeKinds(const GpuBvh& bvh, const RayKinds& kinds, const TraceBenchOptions& options = {}) {
  std::array<double, 3> mrays{};
  for (int k = 0; k < 3; ++k) {
    const Result<TraceTiming> t = timeTrace(bvh, kinds[k], RayKinds::kQueries[k], options);
    if (t) mrays[std::size_t(k)] = t->mraysPerSecond();
  }
  return mrays;
}

/// Mismatches per row re-decided in double precision (brute force over the triangles).
constexpr std::size_t kArbitrationCap = 400;

/// The persistent kernels with registers capped for more resident warps
/// (TraceScheduling::PersistentHighOccupancy): their speed, and answers that
/// must equal the uncapped kernels' bit for bit (spills change no arithmetic).
void occupancyRow(const char* sceneName, const char* kind, const GpuBvh& bvh, const std::vector<Ray>& rays,
                  TraceQuery query, const std::vector<GpuHit>& plainHits, const std::vector<std::uint8_t>& plainOccluded,
                  double uncappedMrays) {
  bool same = false;
  if (query == TraceQuery::Closest) {
    const Result<std::vector<GpuHit>> capped = traceClosest(bvh, rays, TraceScheduling::PersistentHighOccupancy);
    same = capped && capped->size() == plainHits.size() &&
           std::equal(plainHits.begin(), plainHits.end(), capped->begin(), [](const GpuHit& a, const GpuHit& b) {
             return std::memcmp(&a, &b, sizeof(GpuHit)) == 0;
           });
  } else {
    const Result<std::vector<std::uint8_t>> capped = traceAny(bvh, rays, TraceScheduling::PersistentHighOccupancy);
    same = capped && capped.value() == plainOccluded;
  }
  allPassed = allPassed && same;
  TraceBenchOptions options;
  options.scheduling = TraceScheduling::PersistentHighOccupancy;
  const Result<TraceTiming> t = timeTrace(bvh, rays, query, options);
  const double mrays = t ? t->mraysPerSecond() : 0.0;
  row("%-12s %-14s registers capped for 62.5%% occupancy %9.1f Mr/s (%.2fx); answers %s", sceneName, kind, mrays,
      uncappedMrays > 0.0 ? mrays / uncappedMrays : 0.0, same ? "identical, ok" : "DIFFER (FAIL)");
}

void traceRow(const char* sceneName, const char* kind, const GpuBvh& bvh, const EmbreeScene& embree,
              const TriangleSoup& soup, const std::vector<Ray>& rays, TraceQuery query, bool timeIt) {
  const EmbreeRun reference = traceEmbree(embree, soup, rays, query);
  HitComparison c;
  std::vector<GpuHit> gpuHits;
  std::vector<std::uint8_t> gpuOccluded;
  if (query == TraceQuery::Closest) {
    Result<std::vector<GpuHit>> gpu = traceClosest(bvh, rays);
    if (!gpu) { std::printf("error: %s\n", gpu.error().message.c_str()); allPassed = false; return; }
    gpuHits = std::move(gpu.value());
    c = compareClosestHits(reference.hits, gpuHits);
    arbitrateClosestHits(c, soup.vertices, rays, reference.hits, gpuHits, kArbitrationCap);
  } else {
    Result<std::vector<std::uint8_t>> gpu = traceAny(bvh, rays);
    if (!gpu) { std::printf("error: %s\n", gpu.error().message.c_str()); allPassed = false; return; }
    gpuOccluded = std::move(gpu.value());
    c = compareOcclusion(reference.occluded, gpuOccluded);
    arbitrateOcclusion(c, soup.vertices, rays, reference.occluded, gpuOccluded, kArbitrationCap);
  }
  // Every mismatch is re-decided in double precision (validation/exact_reference.h)
  // up to kArbitrationCap rays. Rays aimed at edges and vertices and along
  // edges disagree with Embree too often for all of them to be arbitrated by
  // brute force: there none of the arbitrated may be ours, the rest is
  // reported. Grazing rays pass two triangles at nearly one distance too often
  // for 99.99% to name the same one: there every mismatch must be arbitrated.
  const std::string k(kind);
  const bool sampled = k == "edge/vertex" || k == "along-edge";
  const bool ok = sampled ? c.candidateErrors == 0
                          : (k == "grazing" ? c.candidateErrors + c.undecided == 0 : c.acceptable());
  allPassed = allPassed && ok;
  double persistent = 0.0, simple = 0.0, speculative = 0.0;
  if (timeIt) {
    TraceBenchOptions options;
    const Result<TraceTiming> p = timeTrace(bvh, rays, query, options);
    options.scheduling = TraceScheduling::OneRayPerThread;
    const Result<TraceTiming> s = timeTrace(bvh, rays, query, options);
    if (p) persistent = p->mraysPerSecond();
    if (s) simple = s->mraysPerSecond();
    if (query == TraceQuery::Any) {
      // What speculative any-hit traversal would gain, in the same run.
      options.scheduling = TraceScheduling::PersistentSpeculative;
      const Result<TraceTiming> n = timeTrace(bvh, rays, query, options);
      if (n) speculative = n->mraysPerSecond();
    }
  }
  const double bestGpu = std::max(persistent, simple);
  row("%-12s %-14s %9zu %9.5f %7zu %6zu | %6zu %6zu %6zu %6zu %4s | %9.1f %9.1f %8.1f %7.1fx", sceneName, kind,
      rays.size(),
      100.0 * c.sameFraction(), c.ties, c.mismatches, c.referenceErrors, c.roundingTies, c.candidateErrors,
      c.undecided, ok ? "ok" : "FAIL", persistent, simple,
      reference.mraysPerSecond, reference.mraysPerSecond > 0 ? bestGpu / reference.mraysPerSecond : 0.0);
  if (speculative > 0.0)
    row("%-12s %-14s persistent with speculation %9.1f Mr/s: speculation gains %.2fx", sceneName, kind, speculative,
        speculative / persistent);
  if (timeIt) occupancyRow(sceneName, kind, bvh, rays, query, gpuHits, gpuOccluded, persistent);
}

void traversalScene(const char* name, const Scene& scene, int width, int height) {
  const TriangleSoup soup = flattenScene(scene);
  const Result<GpuBvh> built = buildGpuBvh(soup.vertices);
  if (!built) { std::printf("error: %s\n", built.error().message.c_str()); allPassed = false; return; }
  const GpuBvh& bvh = built.value();
  const auto embreeStart = std::chrono::steady_clock::now();
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  const double embreeSeconds = seconds(embreeStart);
  if (!embree) { std::printf("error: %s\n", embree.error().message.c_str()); allPassed = false; return; }
  row("%-12s BVH: %zu triangles, build %.1f ms (Embree %.1f ms), %zu nodes, %zu leaves, depth %d, SAH %.1f, %.1f device bytes/triangle",
      name, bvh.stats.triangles, bvh.stats.buildSeconds * 1e3, embreeSeconds * 1e3, bvh.stats.nodes, bvh.stats.leaves,
      bvh.stats.maxDepth, bvh.stats.sahCost, bvh.stats.bytesPerTriangle());

  const RayKinds kinds = rayKinds(scene, soup, *embree.value(), primaryRays(scene.camera, width, height));
  for (int k = 0; k < 3; ++k)
    traceRow(name, RayKinds::kNames[k], bvh, *embree.value(), soup, kinds[k], RayKinds::kQueries[k], true);
  const std::pair<HardRayKind, const char*> hard[] = {{HardRayKind::StartOnSurface, "start-surface"},
                                                      {HardRayKind::Grazing, "grazing"},
                                                      {HardRayKind::AtEdgeOrVertex, "edge/vertex"}};
  for (const auto& [kind, label] : hard)
    traceRow(name, label, bvh, *embree.value(), soup, hardRays(soup, kind, 200000, 4), TraceQuery::Closest, false);
  traceRow(name, "along-edge", bvh, *embree.value(), soup, hardRays(soup, HardRayKind::AlongEdge, 200000, 4),
           TraceQuery::Any, false);
}

/// The same rays in 8 x 4 pixel tiles instead of scanlines (validation/ray_sets.h),
/// on `bvh`: what ray order alone is worth to the kernels.
void rayOrderRow(const char* name, const Scene& scene, const TriangleSoup& soup, const EmbreeScene& embree,
                 const GpuBvh& bvh, int width, int height) {
  const std::array<double, 3> mrays =
      timeKinds(bvh, rayKinds(scene, soup, embree, tiledPrimaryRays(scene.camera, width, height)));
  row("%-12s rays in 8x4 pixel tiles, default BVH | primary %7.1f shadow %7.1f diffuse %7.1f Mr/s", name, mrays[0],
      mrays[1], mrays[2]);
}

/// The shadow and diffuse sets with several rays per primary hit, each pass
/// with its own random targets or directions, the passes one after another
/// (pass 0 is the table's set). The 1920 x 1080 image's 478k hits on the 1M
/// sphere are only a couple of rays per thread a large GPU holds at once
/// (SMs x 2048 threads; bench/gpu.md works it out for the card measured):
/// too few to fill it, so the slowest rays of each warp set the time. A
/// renderer's batch of light samples or bounces is several times that.
void batchSizeRow(const char* name, const Scene& scene, const TriangleSoup& soup, const RayKinds& kinds,
                  const GpuBvh& bvh) {
  for (int perHit : {1, 4, 16}) {
    std::vector<Ray> shadow = kinds.shadow, diffuse = kinds.diffuse;
    for (int pass = 1; pass < perHit; ++pass) {
      const std::vector<Ray> s =
          shadowRays(soup, kinds.primary, kinds.primaryHits, scene.bounds(), kShadowSeed + 100 * pass);
      const std::vector<Ray> d = diffuseRays(soup, kinds.primary, kinds.primaryHits, kDiffuseSeed + 100 * pass);
      shadow.insert(shadow.end(), s.begin(), s.end());
      diffuse.insert(diffuse.end(), d.begin(), d.end());
    }
    const Result<TraceTiming> ts = timeTrace(bvh, shadow, TraceQuery::Any);
    const Result<TraceTiming> td = timeTrace(bvh, diffuse, TraceQuery::Closest);
    row("%-12s %2d rays per hit, one batch | shadow %8zu rays %7.1f Mr/s | diffuse %8zu rays %7.1f Mr/s", name, perHit,
        shadow.size(), ts ? ts->mraysPerSecond() : 0.0, diffuse.size(), td ? td->mraysPerSecond() : 0.0);
  }
}

/// The builder's two knobs against the three ray kinds on one scene: which
/// leaf size and traversal cost the kernels like (answers are not compared
/// here; any valid BVH gives the same hits).
void bvhVariants(const char* name, const Scene& scene, int width, int height) {
  const TriangleSoup soup = flattenScene(scene);
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  if (!embree) { std::printf("error: %s\n", embree.error().message.c_str()); allPassed = false; return; }
  const RayKinds kinds = rayKinds(scene, soup, *embree.value(), primaryRays(scene.camera, width, height));
  const std::pair<int, float> variants[] = {{4, 1.0f}, {2, 1.0f}, {8, 1.0f}, {4, 0.5f}, {4, 2.0f}};
  std::optional<GpuBvh> defaultBvh;
  for (const auto& [leaf, cost] : variants) {
    BvhBuildOptions options;
    options.maxLeafTriangles = leaf;
    options.traversalCost = cost;
    Result<GpuBvh> bvh = buildGpuBvh(soup.vertices, options);
    if (!bvh) { std::printf("error: %s\n", bvh.error().message.c_str()); allPassed = false; return; }
    const std::array<double, 3> mrays = timeKinds(bvh.value(), kinds);
    row("%-12s BVH leaf <= %d, traversal cost %.1f: %6zu nodes, %5.1f bytes/triangle, SAH %6.1f | primary %7.1f "
        "shadow %7.1f diffuse %7.1f Mr/s",
        name, leaf, double(cost), bvh->stats.nodes, bvh->stats.bytesPerTriangle(), bvh->stats.sahCost, mrays[0],
        mrays[1], mrays[2]);
    const BvhBuildOptions defaults;
    if (leaf == defaults.maxLeafTriangles && cost == defaults.traversalCost) defaultBvh = std::move(bvh.value());
  }
  if (defaultBvh) {
    rayOrderRow(name, scene, soup, *embree.value(), *defaultBvh, width, height);
    batchSizeRow(name, scene, soup, kinds, *defaultBvh);
  }
}

/// Every precision on one random system: a full solve against the double
/// reference (error, iterations, convergence history), then 40 iterations back
/// to back for the timing, against copy bandwidth and cuBLAS SGEMM.
void jacobiSize(std::size_t n, double copyGbs) {
  const auto start = std::chrono::steady_clock::now();
  const RandomSystem system = makeRandomSystem(n, 1000 + n);
  const int iterations = 500;
  const double tolerance = 1e-6;
  const ReferenceSolution reference = solveJacobiReference(system, tolerance, iterations);
  std::string error;
  const double sgemm = measureSgemmMs(n, error);
  double floatMs = 0.0;
  for (MatrixPrecision p : {MatrixPrecision::Float, MatrixPrecision::Half, MatrixPrecision::BFloat16}) {
    JacobiOptions check;
    check.tolerance = tolerance;
    check.maxIterations = iterations;
    check.residualEvery = 1;
    check.precision = p;
    const Result<JacobiResult> solved = solveJacobiOnDevice(system.f.data(), n, system.rho.data(), system.emission.data(), check);
    if (!solved) { std::printf("error: %s\n", solved.error().message.c_str()); allPassed = false; return; }
    const double relError = relativeL2(solved->radiosity, reference.radiosity);
    // The convergence history, iterate by iterate, while far above float rounding.
    bool sameHistory = std::abs(solved->iterations - reference.iterations) <= 2;
    for (std::size_t k = 0; k < solved->history.size() && k < reference.history.size(); ++k) {
      if (reference.history[k] < 1e-4) break;
      sameHistory = sameHistory && std::abs(solved->history[k] - reference.history[k]) <= 1e-2 * reference.history[k];
    }
    JacobiOptions timed;
    timed.tolerance = 0.0;
    timed.maxIterations = 40;
    timed.residualEvery = 1000;  // the residual at the first and the last iteration only
    timed.precision = p;
    const Result<JacobiResult> t = solveJacobiOnDevice(system.f.data(), n, system.rho.data(), system.emission.data(), timed);
    if (!t) { std::printf("error: %s\n", t.error().message.c_str()); allPassed = false; return; }
    if (p == MatrixPrecision::Float) floatMs = t->msPerIteration;
    // Bytes: F once, plus B read (3 floats per column) and E, rho, B written per row.
    const double bytes = t->matrixBytes + 3.0 * 4.0 * double(n) * 4.0;
    const double gbs = bytes / (t->msPerIteration * 1e6);
    const bool ok = p != MatrixPrecision::Float || (relError < 1e-5 && sameHistory);
    allPassed = allPassed && ok;
    row("jacobi n=%-6zu %-5s it=%3d (ref %3d)  %8.3f ms/it %8.1f GB/s %5.2f of copy | SGEMM %8.3f ms, %5.2fx SGEMM | "
        "%5.2fx float | rel L2 vs double %.2e%s %s",
        n, matrixPrecisionName(p), solved->iterations, reference.iterations, t->msPerIteration, gbs,
        copyGbs > 0 ? gbs / copyGbs : 0.0, sgemm, sgemm > 0 ? sgemm / t->msPerIteration : 0.0,
        t->msPerIteration > 0 ? floatMs / t->msPerIteration : 0.0, relError,
        p == MatrixPrecision::Float ? (sameHistory ? ", same history" : ", HISTORY DIFFERS") : "", ok ? "ok" : "FAIL");
  }
  std::printf("  (n=%zu took %.1f s)\n", n, seconds(start));
}

/// One launch per ray kind on the 1M mesh and nothing else, for a profiler
/// (tools/gpu_validate.sh runs Nsight Compute on it where the machine has it).
int profileRun() {
  if (deviceCount() == 0) return 2;
  const Scene scene = makeBumpySphereScene(1000000);
  const TriangleSoup soup = flattenScene(scene);
  const Result<GpuBvh> bvh = buildGpuBvh(soup.vertices);
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  if (!bvh || !embree) return 1;
  const RayKinds kinds = rayKinds(scene, soup, *embree.value(), primaryRays(scene.camera, 1920, 1080));
  TraceBenchOptions once;
  once.warmup = 0;
  once.repeats = 1;
  const std::array<double, 3> mrays = timeKinds(bvh.value(), kinds, once);
  for (int k = 0; k < 3; ++k)
    std::printf("profile %s: %zu rays, %.1f Mr/s\n", RayKinds::kNames[k], kinds[k].size(), mrays[std::size_t(k)]);
  return 0;
}

int run() {
  const auto start = std::chrono::steady_clock::now();
  if (deviceCount() == 0) {
    std::printf("no CUDA device: %s\n", deviceDescription(0).c_str());
    return 2;
  }
  row("device: %s", deviceDescription(0).c_str());
  table.push_back("scene        rays               count    ident%    ties   mism | refErr rndTie ourErr undec      | GPU-pers Mr/s GPU-1/thr Embree(CPU)  GPU/Embree");
  table.push_back("  (mism: neither the same triangle nor a tie; each re-decided in double precision, up to "
                  + std::to_string(kArbitrationCap) + " per row: Embree's error, a rounding tie at an edge, ours, or undecided)");
  std::printf("%s\n", table.back().c_str());

  Diagnostics diagnostics;
  const char* root = std::getenv("PENUMBRA_SOURCE_DIR");  // for binaries built elsewhere
  Result<Scene> cornell = loadScene(std::string(root ? root : PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json", diagnostics);
  if (!cornell) { std::printf("error: %s\n", cornell.error().message.c_str()); return 1; }
  traversalScene("cornell", cornell.value(), 1920, 1080);
  traversalScene("sphere-100k", makeBumpySphereScene(100000), 1920, 1080);
  traversalScene("sphere-1M", makeBumpySphereScene(1000000), 1920, 1080);
  traversalScene("soup-1M", makeTriangleSoupScene(1000000, 5), 1920, 1080);
  bvhVariants("sphere-1M", makeBumpySphereScene(1000000), 1920, 1080);
  std::printf("  (traversal took %.1f s)\n", seconds(start));

  std::string error;
  const double copy = measureCopyBandwidth(std::size_t(2) << 30, error);
  row("device copy bandwidth (D2D, 2 GiB, read+write): %.1f GB/s %s", copy, error.c_str());
  for (std::size_t n : {1024, 4096, 8192, 16384, 32768}) jacobiSize(n, copy);
  bench::multiGpuJacobiRows();
  bench::formFactorRows(root ? root : PENUMBRA_SOURCE_DIR);

  std::printf("\n==== summary (%.1f s) ====\n", seconds(start));
  for (const std::string& line : table) std::printf("%s\n", line.c_str());
  std::printf("validation: %s\n", allPassed ? "PASSED" : "FAILED");
  return allPassed ? 0 : 1;
}

}  // namespace
}  // namespace penumbra::cuda

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--profile") return penumbra::cuda::profileRun();
  return penumbra::cuda::run();
}
