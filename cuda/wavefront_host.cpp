// The host backend of the wavefront renderer (the stages of
// cuda/wavefront_stages.h in plain loops on this thread), and renderOnGpu,
// which flattens the scene, runs the sample passes over the image's row
// bands on the workers, stops where it is asked to, and turns the film sums
// and figures into the image, its layers and the stats.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>

#include "cuda/device.h"
#include "cuda/jacobi.h"
#include "cuda/wavefront.h"
#include "cuda/wavefront_driver.h"
#include "engine/progress.h"
#include "engine/sample_passes.h"

namespace penumbra::cuda {

namespace {

using Clock = std::chrono::steady_clock;

class HostBackend {
 public:
  template <class T>
  using Buffer = std::vector<T>;

  template <class T>
  Status reserve(Buffer<T>& b, std::size_t n) {
    if (b.size() < n) b.resize(n);
    return {};
  }
  template <class T>
  T* data(Buffer<T>& b) {
    return b.data();
  }
  template <class T>
  Status copyIn(Buffer<T>& b, const std::vector<T>& host) {
    if (b.size() < host.size()) b.resize(host.size());
    std::copy(host.begin(), host.end(), b.begin());
    return {};
  }
  template <class T>
  Status copyOut(Buffer<T>& b, std::size_t n, std::vector<T>& host) {
    host.assign(b.begin(), b.begin() + std::ptrdiff_t(n));
    return {};
  }
  template <class Stage>
  Status launch(const char* name, std::uint32_t count, const Stage& stage) {
    const Clock::time_point start = Clock::now();
    for (std::uint32_t i = 0; i < count; ++i) stage(i);
    stageMs[name] += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return {};
  }

  std::map<std::string, double> stageMs;
};

class HostWorker final : public WavefrontWorker {
 public:
  HostWorker(const WavefrontScene& scene, const WorkerSetup& setup) : driver_(backend_, hostView(scene), setup) {}
  Status run(WavefrontFilm& film, const SampleSpan& span, const WaveHooks& hooks) override {
    return driver_.run(film, span, hooks);
  }
  Status store() override { return driver_.store(); }
  WavefrontFigures figures() const override { return driver_.figures(); }
  std::string device() const override { return "host (the wavefront stages on one CPU thread)"; }

 private:
  HostBackend backend_;
  mutable WavefrontDriver<HostBackend> driver_;
};

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double mraysPerSecond(std::uint64_t rays, double ms) { return ms > 0.0 ? double(rays) / (ms * 1e3) : 0.0; }

/// Adds one worker's figures to the run's: counts and kernel times sum (so
/// per-kind rates over several GPUs are per GPU-second).
void accumulate(WavefrontFigures& total, const WavefrontFigures& f) {
  total.primaryRays += f.primaryRays;
  total.shadowRays += f.shadowRays;
  total.secondaryRays += f.secondaryRays;
  total.cutByDepth += f.cutByDepth;
  total.cutByWeight += f.cutByWeight;
  total.waves += f.waves;
  for (const auto& [stage, ms] : f.stageMs) total.stageMs[stage] += ms;
}

/// What the passes over the bands leave.
struct BandsDone {
  std::vector<WavefrontFilm> films;  // by band, top to bottom
  WavefrontFigures figures;
  std::string device;
  Completion completion = Completion::Complete;
  std::uint64_t adaptivePixels = 0;
  double seconds = 0.0;
};

/// Runs `body(worker)` on every worker at once, one thread each (none with
/// one worker); the first failure is kept and the others stop early.
class WorkerPool {
 public:
  explicit WorkerPool(std::size_t count) : workers_(count) {}
  std::vector<std::unique_ptr<WavefrontWorker>>& workers() { return workers_; }
  bool failed() const { return failed_.load(); }
  void fail(const std::string& message) {
    std::lock_guard<std::mutex> lock(lock_);
    if (failure_.empty()) failure_ = message;
    failed_ = true;
  }
  const std::string& failure() const { return failure_; }

  template <class Body>
  void each(Body&& body) {
    if (workers_.size() == 1) {
      body(std::size_t(0));
      return;
    }
    std::vector<std::thread> threads;
    for (std::size_t w = 0; w < workers_.size(); ++w) threads.emplace_back([&body, w] { body(w); });
    for (std::thread& t : threads) t.join();
  }

 private:
  std::vector<std::unique_ptr<WavefrontWorker>> workers_;
  std::atomic<bool> failed_{false};
  std::mutex lock_;
  std::string failure_;
};

/// The sample passes of raytrace's render() over the image's rows. Each pass
/// shares the row bands out dynamically: a worker (a GPU, or a host thread)
/// takes the next band from a shared counter until none is left. With one
/// worker the whole image is one band, whose sums stay on the GPU from pass
/// to pass; with N, 4N bands balance uneven rows, and each band's sums go to
/// the host after each of its runs, since the next pass may give it to
/// another worker. A cancellation stops every worker before its next wave,
/// a time limit after the pass that reaches it; a pixel keeps every wave it
/// took, so the sums hold samples [0, n) of every pixel of a band.
Result<BandsDone> renderBands(const WavefrontScene& flat, const GpuRenderOptions& options,
                              const std::vector<int>& devices) {
  const std::uint32_t width = flat.settings.width, height = flat.settings.height;
  const std::uint32_t spp = flat.settings.samplesPerPixel;
  const std::uint32_t workerCount = std::uint32_t(devices.size());
  const std::uint32_t bands = std::min(height, workerCount == 1 ? 1u : 4u * workerCount);
  const std::uint32_t rowsPerBand = (height + bands - 1) / bands;
  const WorkerSetup setup{options.maxPathsPerWave, options.aovs.has(Aov::Variance), options.aovs.needsFirstHits()};

  BandsDone out;
  for (std::uint32_t y0 = 0; y0 < height; y0 += rowsPerBand)
    out.films.emplace_back(y0, std::min(height, y0 + rowsPerBand), width, setup.moments, setup.firstHits);

  // Adaptive sampling takes its first round in one pass, as raytrace's
  // Whitted does (its tiles decide which pixels to refine from the whole round).
  const bool adaptive = flat.adaptiveRounds > 1;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> passes =
      adaptive ? std::vector<std::pair<std::uint32_t, std::uint32_t>>{{0, spp}} : samplePasses(spp);
  if (options.maxPasses > 0 && options.maxPasses < passes.size()) passes.resize(options.maxPasses);
  const std::uint32_t extra = adaptive ? spp * std::uint32_t(flat.adaptiveRounds - 1) : 0u;

  const std::uint64_t pixels = std::uint64_t(width) * height;
  const std::uint64_t total = pixels * (std::uint64_t(spp) + extra);
  Progress progress("render", total, "samples", options.showProgress);
  std::atomic<std::uint64_t> samplesDone{0};
  const auto advance = [&](std::uint64_t samples) {
    progress.advance(samples);
    const std::uint64_t done = samplesDone.fetch_add(samples) + samples;
    if (options.onProgress) options.onProgress(done, total);
  };

  WorkerPool pool(devices.size());
  pool.each([&](std::size_t w) {
    Result<std::unique_ptr<WavefrontWorker>> made = options.backend == GpuBackend::Host
                                                        ? makeHostWorker(flat, setup)
                                                        : makeDeviceWorker(flat, devices[w], setup);
    if (!made) return pool.fail(made.error().message);
    pool.workers()[w] = std::move(made.value());
  });
  if (pool.failed()) return Error{pool.failure()};

  const auto cancelled = [&] { return options.cancel && options.cancel->requested(); };
  const WaveHooks hooks{[&] { return pool.failed() || cancelled(); }, advance};
  const auto runPass = [&](const SampleSpan& span) {
    std::atomic<std::uint32_t> next{0};
    pool.each([&](std::size_t w) {
      WavefrontWorker& worker = *pool.workers()[w];
      for (std::uint32_t band = next++; band < out.films.size() && !hooks.stop(); band = next++) {
        WavefrontFilm& film = out.films[band];
        if (span.refine && std::find(film.refine.begin(), film.refine.end(), 1) == film.refine.end()) continue;
        Status s = worker.run(film, span, hooks);
        if (s && workerCount > 1) s = worker.store();
        if (!s) return pool.fail(s.message());
      }
    });
  };
  const auto storeAll = [&] {
    pool.each([&](std::size_t w) {
      if (Status s = pool.workers()[w]->store(); !s) pool.fail(s.message());
    });
  };

  const Clock::time_point start = Clock::now();
  for (const auto& [first, last] : passes) {
    runPass(SampleSpan{first, last, false});
    if (pool.failed()) return Error{pool.failure()};
    if (std::any_of(out.films.begin(), out.films.end(), [&](const WavefrontFilm& f) { return f.samplesDone < last; })) {
      out.completion = Completion::Cancelled;
      break;
    }
    if (options.timeLimitSeconds > 0.0 && last < spp && secondsSince(start) >= options.timeLimitSeconds) {
      out.completion = Completion::TimeLimit;
      break;
    }
  }
  storeAll();
  if (pool.failed()) return Error{pool.failure()};
  if (adaptive && out.completion == Completion::Complete && passes.back().second == spp) {
    // raytrace/whitted.cpp: Mitchell's contrast of the first round decides.
    std::uint64_t kept = 0;
    for (WavefrontFilm& film : out.films)
      for (std::size_t p = 0; p < film.pixels(); ++p) {
        const float lo = film.low[p], hi = film.high[p];
        film.refine[p] = hi > 0.0f && (hi - lo) / (hi + lo) > flat.adaptiveThreshold ? 1 : 0;
        out.adaptivePixels += film.refine[p];
        kept += 1 - film.refine[p];
      }
    advance(kept * extra);  // the pixels that take no extra samples are done with them
    if (out.adaptivePixels > 0) {
      runPass(SampleSpan{spp, spp + extra, true});
      storeAll();
      if (pool.failed()) return Error{pool.failure()};
      if (std::any_of(out.films.begin(), out.films.end(), [&](const WavefrontFilm& f) {
            return f.refineDone < extra && std::find(f.refine.begin(), f.refine.end(), 1) != f.refine.end();
          }))
        out.completion = Completion::Cancelled;
    }
  }
  out.seconds = secondsSince(start);
  progress.finish();
  for (const std::unique_ptr<WavefrontWorker>& worker : pool.workers()) accumulate(out.figures, worker->figures());
  out.device = pool.workers()[0]->device();
  if (workerCount > 1) out.device = std::to_string(workerCount) + " x " + out.device;
  return Result<BandsDone>(std::move(out));
}

/// The film's pixels and layers into the image's rows.
void resolve(const WavefrontFilm& film, std::uint32_t width, Image& image) {
  const bool moments = !film.squaredWeightSum.empty(), firstHits = !film.firstHitWeight.empty();
  for (std::size_t i = 0; i < film.pixels(); ++i) {
    const std::size_t at = std::size_t(film.y0) * width + i;
    image.pixels[at] = film.weightSum[i] == 0.0 ? Rgb(0.0f) : Rgb(film.weightedSum[i] / film.weightSum[i]);
    if (image.layers.empty()) continue;
    AovPixel aov;
    if (firstHits) {
      aov.firstHitWeight = film.firstHitWeight[i];
      aov.coverage = film.coverage[i];
      aov.albedo = film.albedo[i];
      aov.normal = film.normal[i];
      aov.depth = film.depth[i];
    }
    if (moments)
      aov.variance = weightedMeanVariance(film.weightedSum[i], film.weightSum[i], film.squaredWeightedSquares[i],
                                          film.squaredWeightedSum[i], film.squaredWeightSum[i]);
    writeAovPixel(image.layers, at, aov);
  }
}

}  // namespace

WavefrontFilm::WavefrontFilm(std::uint32_t first, std::uint32_t last, std::uint32_t width, bool moments,
                             bool firstHits)
    : y0(first), y1(last) {
  const std::size_t n = std::size_t(last - first) * width;
  weightedSum.assign(n, DVec3(0.0));
  weightSum.assign(n, 0.0);
  low.assign(n, kInfinity);
  high.assign(n, 0.0f);
  rejected.assign(n, 0u);
  refine.assign(n, 0);
  if (moments) {
    squaredWeightedSquares.assign(n, DVec3(0.0));
    squaredWeightedSum.assign(n, DVec3(0.0));
    squaredWeightSum.assign(n, 0.0);
  }
  if (firstHits) {
    firstHitWeight.assign(n, 0.0);
    coverage.assign(n, 0.0);
    albedo.assign(n, DVec3(0.0));
    normal.assign(n, DVec3(0.0));
    depth.assign(n, kInfinity);
  }
}

Result<std::unique_ptr<WavefrontWorker>> makeHostWorker(const WavefrontScene& scene, const WorkerSetup& setup) {
  return std::unique_ptr<WavefrontWorker>(std::make_unique<HostWorker>(scene, setup));
}

Result<GpuRenderOutput> renderOnGpu(const Scene& scene, const RenderSettings& settings,
                                    const GpuRenderOptions& options) {
  if (options.backend == GpuBackend::Device && deviceCount() == 0)
    return Error{"--device cuda: " + deviceDescription(options.device) + "; use --device cpu"};
  std::vector<int> devices{options.device};
  if (options.backend == GpuBackend::Device && (options.gpus != 1 || options.forceVirtualGpus > 0)) {
    Result<std::vector<int>> chosen = selectDevices(options.gpus, options.forceVirtualGpus);
    if (!chosen) return Error{"--device cuda: " + chosen.error().message};
    devices = chosen.value();
  } else if (options.backend == GpuBackend::Host) {
    const int workers = options.forceVirtualGpus > 0 ? options.forceVirtualGpus : std::max(1, options.gpus);
    devices.assign(std::size_t(workers), 0);
  }
  const Clock::time_point buildStart = Clock::now();
  Result<WavefrontScene> prepared = prepareWavefrontScene(scene, settings);
  if (!prepared) return prepared.error();
  const WavefrontScene& flat = prepared.value();
  const double buildSeconds = secondsSince(buildStart);

  const std::uint32_t width = flat.settings.width, height = flat.settings.height;
  Result<BandsDone> rendered = renderBands(flat, options, devices);
  if (!rendered) return rendered.error();
  const BandsDone& done = rendered.value();
  const WavefrontFigures& f = done.figures;

  GpuRenderOutput out;
  out.image = Image(int(width), int(height));
  out.image.layers = makeAovLayers(options.aovs, int(width), int(height));
  std::uint64_t rejected = 0;
  out.samplesAll = flat.settings.samplesPerPixel;
  out.samplesMost = 0;
  for (const WavefrontFilm& film : done.films) {
    resolve(film, width, out.image);
    for (std::uint32_t r : film.rejected) rejected += r;
    out.samplesAll = std::min(out.samplesAll, film.samplesDone);
    out.samplesMost = std::max(out.samplesMost, film.samplesDone);
  }
  out.completion = done.completion;

  Stats& st = out.stats;
  st.set("device", done.device);
  st.set("gpu.backend", std::string(options.backend == GpuBackend::Host ? "host" : "cuda"));
  st.set("gpu.count", std::int64_t(devices.size()));
  st.set("bvh.build_seconds", buildSeconds);
  st.set("bvh.nodes", std::int64_t(flat.bvh.stats.nodes));
  st.set("bvh.device_bytes", std::int64_t(flat.bvh.stats.deviceBytes()));
  st.set("scene.triangles", std::int64_t(flat.triangles.size()));
  st.set("scene.shapes", std::int64_t(flat.shapes.size()));
  st.set("scene.area_lights", std::int64_t(flat.emitters.size()));
  st.set("render.integrator", settings.integrator);
  st.set("render.seconds", done.seconds);
  st.set("render.spp", std::int64_t(flat.settings.samplesPerPixel));
  st.set("render.samples_done", std::int64_t(out.samplesAll));
  if (out.partial())
    st.set("render.partial", std::string(out.completion == Completion::Cancelled ? "cancelled" : "time limit"));
  st.set("render.waves", std::int64_t(f.waves));
  st.set("render.rejected_samples", std::int64_t(rejected));
  if (flat.adaptiveRounds > 1) st.set("render.adaptive_pixels", std::int64_t(done.adaptivePixels));
  double kernelMs = 0.0;
  for (const auto& [stage, ms] : f.stageMs) {
    st.set("gpu.kernel_ms." + stage, ms);
    kernelMs += ms;
  }
  st.set("gpu.kernel_ms_total", kernelMs);
  auto stageMs = [&](const char* name) {
    const auto it = f.stageMs.find(name);
    return it == f.stageMs.end() ? 0.0 : it->second;
  };
  st.set("rays.primary", std::int64_t(f.primaryRays));
  st.set("rays.shadow", std::int64_t(f.shadowRays));
  st.set("rays.secondary", std::int64_t(f.secondaryRays));
  const std::uint64_t total = f.primaryRays + f.shadowRays + f.secondaryRays;
  st.set("rays.total", std::int64_t(total));
  st.set("rays.primary_mrays_per_second", mraysPerSecond(f.primaryRays, stageMs("trace_primary")));
  st.set("rays.shadow_mrays_per_second", mraysPerSecond(f.shadowRays, stageMs("trace_shadow")));
  st.set("rays.secondary_mrays_per_second", mraysPerSecond(f.secondaryRays, stageMs("trace_secondary")));
  st.set("rays.mrays_per_second", done.seconds > 0.0 ? double(total) / done.seconds * 1e-6 : 0.0);
  if (flat.settings.integrator == WfIntegrator::Whitted) {
    st.set("ray_tree.cut_by_depth", std::int64_t(f.cutByDepth));
    st.set("ray_tree.cut_by_weight", std::int64_t(f.cutByWeight));
  }
  st.set("image.width", std::int64_t(width));
  st.set("image.height", std::int64_t(height));
  return Result<GpuRenderOutput>(std::move(out));
}

}  // namespace penumbra::cuda
