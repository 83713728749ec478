// `penumbra render SCENE -o OUT`: load, render, write the image and the figures.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cuda/wavefront.h"
#include "engine/atomic_file.h"
#include "engine/diagnostics.h"
#include "engine/image_io.h"
#include "engine/progress.h"
#include "engine/scene_loader.h"
#include "radiosity/render_integrators.h"
#include "raytrace/renderer.h"
#include "tools/penumbra/commands.h"

namespace penumbra::cli {
namespace {

struct RenderArgs {
  std::string scene;
  std::string output;
  std::optional<std::string> integrator;
  std::optional<int> spp;
  std::optional<int> maxDepth;
  std::optional<std::uint64_t> seed;
  std::optional<float> minWeight;
  std::optional<float> exposure;
  std::optional<std::string> toneMap;
  std::optional<float> adaptive;
  std::optional<std::string> fresnel;
  std::optional<float> ambient;
  std::optional<int> lightSamples;
  int threads = 0;
  std::string device = "cpu";
  int gpus = 0;  // --device cuda: every visible GPU
  std::string statsFile;
  bool quiet = false;
  bool exrFloat = false;
};

/// Flags override the scene's `render` section, field by field.
void applyOverrides(const RenderArgs& a, RenderSettings& s) {
  if (a.integrator) s.integrator = *a.integrator;
  if (a.spp) s.spp = *a.spp;
  if (a.maxDepth) s.maxDepth = *a.maxDepth;
  if (a.seed) s.seed = *a.seed;
  if (a.minWeight) s.minWeight = *a.minWeight;
  if (a.exposure) s.exposure = *a.exposure;
  if (a.toneMap) s.toneMap = *a.toneMap;
  if (a.adaptive) s.adaptiveThreshold = *a.adaptive;
  if (a.fresnel) s.fresnel = *a.fresnel;
  if (a.ambient) s.ambient = *a.ambient;
  if (a.lightSamples) s.lightSamples = *a.lightSamples;
}

int runRender(const RenderArgs& a) {
  Diagnostics diagnostics;
  Result<Scene> loaded = loadScene(a.scene, diagnostics);
  diagnostics.flush();
  if (!loaded) return reportError(loaded.error().message);
  Scene& scene = loaded.value();

  RenderOptions options;
  options.settings = scene.render;
  applyOverrides(a, options.settings);
  options.threads = a.threads;
  options.showProgress = !a.quiet && Progress::stderrIsTerminal();
  options.integratorFactory = radiosityIntegratorFactory();  // adds radiosity and hybrid

  RenderOutput out;
  if (a.device == "cuda") {
    // The wavefront renderer (cuda/wavefront.h). No device, a build without
    // CUDA or a scene it does not render yet is one message naming --device cpu.
    cuda::GpuRenderOptions gpu;
    gpu.gpus = a.gpus;
    Result<cuda::GpuRenderOutput> rendered = cuda::renderOnGpu(scene, options.settings, gpu);
    if (!rendered) return reportError(rendered.error().message);
    out.image = std::move(rendered.value().image);
    out.stats = std::move(rendered.value().stats);
  } else {
    Result<RenderOutput> rendered = render(scene, options);
    if (!rendered) return reportError(rendered.error().message);
    out = std::move(rendered.value());
    out.stats.set("device", std::string("cpu"));
  }

  ImageMetadata meta;
  meta.spp = options.settings.spp;
  meta.renderSeconds = out.stats.number("render.seconds");
  meta.seed = options.settings.seed;
  meta.scene = std::filesystem::path(a.scene).filename().string();
  meta.integrator = options.settings.integrator;
  DisplayOptions display;
  display.exposure = options.settings.exposure;
  display.toneMap = options.settings.toneMap;
  display.exrFullFloat = a.exrFloat;
  if (Status s = writeImage(a.output, out.image, meta, display); !s) return reportError(s.message());

  out.stats.set("scene.file", a.scene);
  out.stats.set("output.file", a.output);
  if (!a.statsFile.empty()) {
    if (Status s = writeTextAtomically(a.statsFile, out.stats.toJson()); !s) return reportError(s.message());
  }
  if (!a.quiet) fmt::print("{}", out.stats.summary());
  fmt::print("wrote {} ({}x{}, {} spp)\n", a.output, out.image.width, out.image.height, options.settings.spp);
  return 0;
}

}  // namespace

Runner addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene to an image");
  cmd->add_option("scene", args->scene, "Scene file (penumbra/1 JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output,
                  "Output image; the format follows the extension: .exr (linear), .png/.jpg (sRGB, tone-mapped), .hdr, .pfm")
      ->required();
  cmd->add_option("--integrator", args->integrator, "raycast, whitted, path, radiosity (the radiosity solution, B/pi) or hybrid (radiosity's indirect diffuse + Whitted)");
  cmd->add_option("--spp", args->spp, "Samples per pixel (stratified)")->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--max-depth", args->maxDepth, "Bounces: 0 shows only what primary rays see")->check(CLI::Range(0, 1024));
  cmd->add_option("--min-weight", args->minWeight, "Ray-tree branches below this throughput are not traced")
      ->check(CLI::Range(0.0f, 1.0f));
  cmd->add_option("--adaptive", args->adaptive,
                  "whitted: pixels whose samples' contrast exceeds THRESHOLD get up to 4x the samples; 0 = off")
      ->check(CLI::Range(0.0f, 1.0f));
  cmd->add_option("--fresnel", args->fresnel, "whitted: exact or schlick Fresnel weights")
      ->check(CLI::IsMember({"exact", "schlick"}));
  cmd->add_option("--ambient", args->ambient, "whitted: ambient radiance times the diffuse reflectance")
      ->check(CLI::Range(0.0f, 1e6f));
  cmd->add_option("--light-samples", args->lightSamples, "Shadow rays per area light per shading point")
      ->check(CLI::Range(0, 1 << 16));
  cmd->add_option("--threads", args->threads, "Worker threads; 0 uses every core")->check(CLI::Range(0, 4096));
  cmd->add_option("--device", args->device, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}));
  cmd->add_option("--gpus", args->gpus,
                  "--device cuda: share the image's rows over this many GPUs (0: every visible one; "
                  "CUDA_VISIBLE_DEVICES chooses which)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--seed", args->seed, "Seed of every random choice");
  cmd->add_option("--stats", args->statsFile, "Write the run's figures as JSON to this file");
  cmd->add_option("--exposure", args->exposure, "Exposure in stops for .png/.jpg");
  cmd->add_option("--tonemap", args->toneMap, "Tone mapping for .png/.jpg")->check(CLI::IsMember({"clamp", "reinhard", "aces"}));
  cmd->add_flag("--exr-float", args->exrFloat, "Write 32-bit float EXR instead of half");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar and no summary");
  return [args] { return runRender(*args); };
}

}  // namespace penumbra::cli
