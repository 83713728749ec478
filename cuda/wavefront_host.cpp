// The host backend of the wavefront renderer (the stages of
// cuda/wavefront_stages.h in plain loops on this thread), and renderOnGpu,
// which flattens the scene, runs a backend over the image's rows and turns
// the film sums and figures into the image and the stats.
#include <chrono>
#include <string>

#include "cuda/device.h"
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
  if (Status s = driver.run(scene.adaptiveRounds, scene.adaptiveThreshold, rows); !s) return Error{s.message()};
  return Result<WavefrontRows>(std::move(rows));
}

Result<GpuRenderOutput> renderOnGpu(const Scene& scene, const RenderSettings& settings,
                                    const GpuRenderOptions& options) {
  if (options.backend == GpuBackend::Device && deviceCount() == 0)
    return Error{"--device cuda: " + deviceDescription(options.device) + "; use --device cpu"};
  const Clock::time_point buildStart = Clock::now();
  Result<WavefrontScene> prepared = prepareWavefrontScene(scene, settings);
  if (!prepared) return prepared.error();
  const WavefrontScene& flat = prepared.value();
  const double buildSeconds = secondsSince(buildStart);

  const std::uint32_t height = flat.settings.height;
  const Clock::time_point renderStart = Clock::now();
  Result<WavefrontRows> rendered =
      options.backend == GpuBackend::Host ? renderRowsOnHost(flat, 0, height, options.maxPathsPerWave)
                                          : renderRowsOnDevice(flat, options.device, 0, height, options.maxPathsPerWave);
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
