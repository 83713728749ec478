// render(): the calls `penumbra render` makes (tools/penumbra/render_command.cpp),
// into memory instead of a file.
#include <cstdlib>
#include <string_view>

#include "api/access.h"
#include "api/convert.h"
#include "cuda/wavefront.h"
#include "radiosity/render_integrators.h"
#include "raytrace/renderer.h"

namespace penumbra::api {
namespace {

void applyOverrides(const RenderOptions& o, RenderSettings& s) {
  if (!o.integrator.empty()) s.integrator = o.integrator;
  if (o.spp > 0) s.spp = o.spp;
  if (o.maxDepth >= 0) s.maxDepth = o.maxDepth;
  if (o.seed >= 0) s.seed = std::uint64_t(o.seed);
}

}  // namespace

Result<Image> render(const Scene& scene, const RenderOptions& o) {
  return guarded([&]() -> Result<Image> {
    const penumbra::Scene& s = Access::state(scene).scene;
    penumbra::RenderOptions options;
    options.settings = s.render;
    applyOverrides(o, options.settings);
    options.threads = o.threads;
    options.showProgress = false;
    options.integratorFactory = radiosityIntegratorFactory();
    options.timeLimitSeconds = o.timeLimitSeconds;
    if (!o.aovs.empty()) {
      penumbra::Result<AovSet> aovs = AovSet::parse(o.aovs);
      if (!aovs) return Status::error("aovs " + o.aovs + ": " + aovs.error().message);
      options.aovs = aovs.value();
    }
    if (o.progress)
      options.onProgress = [&](std::uint64_t done, std::uint64_t total) {
        o.progress(total ? double(done) / double(total) : 1.0);
      };
    RenderOutput out;
    if (o.device == Device::Cuda) {
      cuda::GpuRenderOptions gpu;
      if (const char* backend = std::getenv("PENUMBRA_GPU_BACKEND"); backend && std::string_view(backend) == "host")
        gpu.backend = cuda::GpuBackend::Host;
      gpu.aovs = options.aovs;
      gpu.timeLimitSeconds = o.timeLimitSeconds;
      if (o.cancel) gpu.cancel = &Access::token(*o.cancel);
      gpu.onProgress = options.onProgress;
      penumbra::Result<cuda::GpuRenderOutput> rendered = cuda::renderOnGpu(s, options.settings, gpu);
      if (!rendered) return Status::error(rendered.error().message);
      out.image = std::move(rendered.value().image);
      out.stats = std::move(rendered.value().stats);
      out.completion = rendered.value().completion;
      out.samplesAll = rendered.value().samplesAll;
      out.samplesMost = rendered.value().samplesMost;
    } else {
      if (o.cancel) options.cancel = &Access::token(*o.cancel);
      penumbra::Result<RenderOutput> rendered = penumbra::render(s, options);
      if (!rendered) return Status::error(rendered.error().message);
      out = std::move(rendered.value());
      out.stats.set("device", std::string("cpu"));
    }
    Image image = toApiImage(out.image);
    image.partial = out.partial();
    image.samples = out.samplesAll;
    image.statsJson = out.stats.toJson();
    return image;
  });
}

}  // namespace penumbra::api
