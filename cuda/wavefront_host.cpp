// The host backend of the wavefront renderer (the stages of
// cuda/wavefront_stages.h in plain loops on this thread), and renderOnGpu,
// which flattens the scene, runs a backend over the image's rows and turns
// the film sums and figures into the image and the stats.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "cuda/device.h"
#include "cuda/jacobi.h"
#include "cuda/wavefront.h"
#include "cuda/wavefront_driver.h"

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

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double mraysPerSecond(std::uint64_t rays, double ms) { return ms > 0.0 ? double(rays) / (ms * 1e3) : 0.0; }

}  // namespace

Result<WavefrontRows> renderRowsOnHost(const WavefrontScene& scene, std::uint32_t y0, std::uint32_t y1,
                                       std::uint32_t maxPathsPerWave) {
  HostBackend backend;
  WavefrontDriver<HostBackend> driver(backend, hostView(scene), y0, y1, maxPathsPerWave);
  WavefrontRows rows;
  rows.y0 = y0;
  rows.y1 = y1;
  rows.device = "host (the wavefront stages on one CPU thread)";
  if (Status s = driver.run(scene.adaptiveRounds, scene.adaptiveThreshold, rows); !s) return s.error();
  return Result<WavefrontRows>(std::move(rows));
}

namespace {

/// Adds one band's figures to the run's: counts and kernel times sum (so
/// per-kind rates over several GPUs are per GPU-second).
void accumulate(WavefrontFigures& total, const WavefrontFigures& f) {
  total.primaryRays += f.primaryRays;
  total.shadowRays += f.shadowRays;
  total.secondaryRays += f.secondaryRays;
  total.rejectedSamples += f.rejectedSamples;
  total.adaptivePixels += f.adaptivePixels;
  total.cutByDepth += f.cutByDepth;
  total.cutByWeight += f.cutByWeight;
  total.waves += f.waves;
  for (const auto& [stage, ms] : f.stageMs) total.stageMs[stage] += ms;
}

/// The image's rows shared out dynamically: each worker (a GPU, or a host
/// thread) takes the next band from a shared counter until none is left.
/// With one worker the whole image is one band, as before; with N, 4N bands
/// balance uneven rows at the cost of one scene upload per band.
Result<WavefrontRows> renderBands(const WavefrontScene& flat, const GpuRenderOptions& options,
                                  const std::vector<int>& devices) {
  const std::uint32_t height = flat.settings.height;
  const std::uint32_t workers = std::uint32_t(devices.size());
  const std::uint32_t bands = std::min(height, workers == 1 ? 1u : 4u * workers);
  const std::uint32_t rowsPerBand = (height + bands - 1) / bands;

  std::vector<std::optional<WavefrontRows>> done(bands);
  std::atomic<std::uint32_t> next{0};
  std::mutex failureLock;
  std::string failure;
  auto work = [&](int device) {
    for (std::uint32_t band = next++; band < bands; band = next++) {
      const std::uint32_t y0 = band * rowsPerBand, y1 = std::min(height, y0 + rowsPerBand);
      if (y0 >= y1) continue;
      Result<WavefrontRows> rows = options.backend == GpuBackend::Host
                                       ? renderRowsOnHost(flat, y0, y1, options.maxPathsPerWave)
                                       : renderRowsOnDevice(flat, device, y0, y1, options.maxPathsPerWave);
      if (!rows) {
        std::lock_guard<std::mutex> lock(failureLock);
        if (failure.empty()) failure = rows.error().message;
        next = bands;  // the others stop after their current band
        return;
      }
      done[band] = std::move(rows.value());
    }
  };
  if (workers == 1) {
    work(devices[0]);
  } else {
    std::vector<std::thread> threads;
    for (int device : devices) threads.emplace_back(work, device);
    for (std::thread& t : threads) t.join();
  }
  if (!failure.empty()) return Error{failure};

  WavefrontRows all;
  all.y0 = 0;
  all.y1 = height;
  all.weightedSum.reserve(std::size_t(flat.settings.width) * height);
  all.weightSum.reserve(std::size_t(flat.settings.width) * height);
  for (std::optional<WavefrontRows>& band : done) {
    if (!band) continue;
    all.weightedSum.insert(all.weightedSum.end(), band->weightedSum.begin(), band->weightedSum.end());
    all.weightSum.insert(all.weightSum.end(), band->weightSum.begin(), band->weightSum.end());
    accumulate(all.figures, band->figures);
    if (all.device.empty()) all.device = band->device;
  }
  if (workers > 1) all.device = std::to_string(workers) + " x " + all.device;
  return Result<WavefrontRows>(std::move(all));
}

}  // namespace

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

  const std::uint32_t height = flat.settings.height;
  const Clock::time_point renderStart = Clock::now();
  Result<WavefrontRows> rendered = renderBands(flat, options, devices);
  if (!rendered) return rendered.error();
  const double renderSeconds = secondsSince(renderStart);
  const WavefrontRows& rows = rendered.value();
  const WavefrontFigures& f = rows.figures;

  GpuRenderOutput out;
  out.image = Image(int(flat.settings.width), int(height));
  for (std::size_t i = 0; i < rows.weightSum.size(); ++i)
    out.image.pixels[std::size_t(rows.y0) * flat.settings.width + i] =
        rows.weightSum[i] == 0.0 ? Rgb(0.0f) : Rgb(rows.weightedSum[i] / rows.weightSum[i]);

  Stats& st = out.stats;
  st.set("device", rows.device);
  st.set("gpu.backend", std::string(options.backend == GpuBackend::Host ? "host" : "cuda"));
  st.set("gpu.count", std::int64_t(devices.size()));
  st.set("bvh.build_seconds", buildSeconds);
  st.set("bvh.nodes", std::int64_t(flat.bvh.stats.nodes));
  st.set("bvh.device_bytes", std::int64_t(flat.bvh.stats.deviceBytes()));
  st.set("scene.triangles", std::int64_t(flat.triangles.size()));
  st.set("scene.shapes", std::int64_t(flat.shapes.size()));
  st.set("scene.area_lights", std::int64_t(flat.emitters.size()));
  st.set("render.integrator", settings.integrator);
  st.set("render.seconds", renderSeconds);
  st.set("render.spp", std::int64_t(flat.settings.samplesPerPixel));
  st.set("render.waves", std::int64_t(f.waves));
  st.set("render.rejected_samples", std::int64_t(f.rejectedSamples));
  if (flat.adaptiveRounds > 1) st.set("render.adaptive_pixels", std::int64_t(f.adaptivePixels));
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
  st.set("rays.mrays_per_second", renderSeconds > 0.0 ? double(total) / renderSeconds * 1e-6 : 0.0);
  if (flat.settings.integrator == WfIntegrator::Whitted) {
    st.set("ray_tree.cut_by_depth", std::int64_t(f.cutByDepth));
    st.set("ray_tree.cut_by_weight", std::int64_t(f.cutByWeight));
  }
  st.set("image.width", std::int64_t(flat.settings.width));
  st.set("image.height", std::int64_t(height));
  return Result<GpuRenderOutput>(std::move(out));
}

}  // namespace penumbra::cuda
