// `penumbra render SCENE -o OUT`: check every input and output, load, render,
// write the image and the figures.
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cuda/wavefront.h"
#include "engine/atomic_file.h"
#include "engine/diagnostics.h"
#include "engine/image_io.h"
#include "engine/progress.h"
#include "radiosity/render_integrators.h"
#include "raytrace/checkpoint.h"
#include "raytrace/render_metadata.h"
#include "raytrace/renderer.h"
#include "tools/penumbra/cli_support.h"
#include "tools/penumbra/commands.h"
#include "tools/penumbra/interrupt.h"

namespace penumbra::cli {
namespace {

// Not a scene setting, so not in engine/settings_limits.h: a week of rendering.
constexpr RealLimit kTimeLimit{"--time-limit", "seconds of rendering after which the current pass is the last", 0.0,
                               7 * 24 * 3600.0};

struct RenderArgs {
  SceneArgs scene;
  std::string output;
  std::optional<std::string> integrator;
  std::optional<int> spp;
  std::optional<int> maxDepth;
  std::optional<std::int64_t> seed;
  std::optional<float> minWeight;
  std::optional<float> exposure;
  std::optional<std::string> toneMap;
  std::optional<float> adaptive;
  std::optional<std::string> fresnel;
  std::optional<std::string> sampler;
  std::optional<float> ambient;
  std::optional<int> lightSamples;
  std::string crop;
  std::string aovs;
  double timeLimit = 0.0;
  int threads = 0;
  std::string device = "cpu";
  int gpus = 0;  // --device cuda: every visible GPU
  std::string statsFile;
  std::string resume;  // --resume CHECKPOINT
  bool quiet = false;
  bool exrFloat = false;
};

/// Flags override the scene's `render` section, field by field.
void applyOverrides(const RenderArgs& a, RenderSettings& s) {
  if (a.integrator) s.integrator = *a.integrator;
  if (a.spp) s.spp = *a.spp;
  if (a.maxDepth) s.maxDepth = *a.maxDepth;
  if (a.seed) s.seed = std::uint64_t(*a.seed);
  if (a.minWeight) s.minWeight = *a.minWeight;
  if (a.exposure) s.exposure = *a.exposure;
  if (a.toneMap) s.toneMap = parseChecked<ToneMap>(*a.toneMap);
  if (a.adaptive) s.adaptiveThreshold = *a.adaptive;
  if (a.fresnel) s.fresnel = parseChecked<FresnelMode>(*a.fresnel);
  if (a.sampler) s.sampler = parseChecked<SamplerKind>(*a.sampler);
  if (a.ambient) s.ambient = *a.ambient;
  if (a.lightSamples) s.lightSamples = *a.lightSamples;
}

Result<TileRect> parseCrop(const std::string& text) {
  TileRect r;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &r.x0, &r.y0, &r.x1, &r.y1, &rest) != 4)
    return Error{fmt::format("--crop {}: expected X0,Y0,X1,Y1 in pixels of the full frame, e.g. 0,0,256,256", text)};
  return r;
}

/// Everything known before the scene is read, so that a typo costs nothing.
Status checkBeforeLoading(const RenderArgs& a, RenderOptions& options) {
  if (!a.aovs.empty()) {
    Result<AovSet> aovs = AovSet::parse(a.aovs);
    if (!aovs) return Error{"--aov " + a.aovs + ": " + aovs.error().message};
    options.aovs = aovs.value();
  }
  if (!a.crop.empty()) {
    Result<TileRect> crop = parseCrop(a.crop);
    if (!crop) return crop.error();
    options.crop = crop.value();
  }
  if (a.device == "cuda" && (options.crop || !a.resume.empty()))
    return Error{"--crop and --resume are not available with --device cuda yet; use --device cpu"};
  std::vector<OutputFile> outputs = {{a.output, "-o", OutputKind::Image}, {a.statsFile, "--stats", OutputKind::Json}};
  // The layers that will need files of their own beside the image.
  for (const ImageLayer& layer : makeAovLayers(options.aovs, 1, 1)) {
    const std::filesystem::path beside = layerFile(a.output, layer);
    if (beside != std::filesystem::path(a.output) && std::filesystem::path(a.output).extension() != ".exr" &&
        !(layer.name == "alpha" && std::filesystem::path(a.output).extension() == ".png"))
      outputs.push_back({beside.string(), "--aov " + layer.name, OutputKind::Image});
  }
  return checkOutputs(outputs);
}

/// "wrote F (W x H, N spp, integrator) in T s (rendering R s, M Mrays/s)": T from the command's start.
std::string summaryLine(const std::string& file, const Image& image, const RenderSettings& s, const RenderOutput& out,
                        double totalSeconds) {
  const double mrays = out.stats.number("rays.mrays_per_second");
  std::string line = fmt::format("wrote {} ({} x {}, {} spp, {}) in {:.2f} s (rendering {:.2f} s", file, image.width,
                                 image.height, s.spp, s.integrator, totalSeconds, out.stats.number("render.seconds"));
  if (mrays > 0.0) line += fmt::format(", {:.1f} Mrays/s", mrays);
  line += ")";
  if (out.partial())
    line += fmt::format("; partial ({}): {} of {} samples per pixel",
                        out.completion == Completion::Cancelled ? "interrupted" : "time limit", out.samplesAll,
                        out.stats.number("render.spp"));
  return line;
}

/// What the render's identity (raytrace/checkpoint.h) lacks: the scene text
/// and the command line's changes to it.
RenderIdentity commandIdentity(const RenderArgs& a, const Scene& scene, const RenderOptions& options) {
  RenderIdentity id = renderIdentity(scene, options);
  id.emplace_back("scene_hash", fileHash(a.scene.file));
  std::string sets;
  for (const std::string& set : a.scene.sets) sets += (sets.empty() ? "" : " ") + set;
  id.emplace_back("set", sets.empty() ? "none" : sets);
  return id;
}

/// For tests that must stop a render at a chosen moment: the environment's
/// PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES=N sends this process SIGINT once N
/// samples are done, through the same path as a user's Ctrl-C.
std::function<void(std::uint64_t, std::uint64_t)> testInterrupt() {
  const char* after = std::getenv("PENUMBRA_TEST_INTERRUPT_AFTER_SAMPLES");
  if (!after || *after == '\0') return {};
  const std::uint64_t samples = std::strtoull(after, nullptr, 10);
  auto sent = std::make_shared<std::atomic<bool>>(false);
  return [samples, sent](std::uint64_t done, std::uint64_t) {
    if (done >= samples && !sent->exchange(true)) std::raise(SIGINT);
  };
}

int runRender(const RenderArgs& a, bool verbose) {
  const auto start = std::chrono::steady_clock::now();
  RenderOptions options;
  if (Status s = checkBeforeLoading(a, options); !s) return reportError(s.message());

  std::optional<RenderCheckpoint> checkpoint;
  if (!a.resume.empty()) {
    Result<RenderCheckpoint> read = readCheckpoint(a.resume);
    if (!read) return reportError(read.error().message);
    checkpoint = std::move(read.value());
  }

  Diagnostics diagnostics;
  Result<Scene> loaded = loadScene(a.scene, diagnostics);
  diagnostics.flush();
  if (!loaded) return reportError(loaded.error().message);
  Scene& scene = loaded.value();

  options.settings = scene.render;
  applyOverrides(a, options.settings);
  options.threads = a.threads;
  options.showProgress = !a.quiet && Progress::stderrIsTerminal();
  options.integratorFactory = radiosityIntegratorFactory();  // adds radiosity and hybrid
  options.timeLimitSeconds = a.timeLimit;
  options.keepState = a.device == "cpu";
  const RenderIdentity identity = commandIdentity(a, scene, options);
  if (checkpoint) {
    if (Status s = checkSameRender(checkpoint->identity, identity); !s)
      return reportError(fmt::format("--resume '{}': {}", a.resume, s.message()));
    options.resume = &checkpoint->state;
  }
  options.onProgress = testInterrupt();

  RenderOutput out;
  const InterruptScope interrupt;
  if (a.device == "cuda") {
    // The wavefront renderer (cuda/wavefront.h). No device, a build without
    // CUDA or a scene it does not render yet is one message naming --device cpu.
    cuda::GpuRenderOptions gpu;
    gpu.gpus = a.gpus;
    // The same stages in loops on this CPU: how a machine without a GPU
    // checks the GPU renderer's images (tools/render_matrix.sh).
    if (const char* backend = std::getenv("PENUMBRA_GPU_BACKEND"); backend && std::string_view(backend) == "host")
      gpu.backend = cuda::GpuBackend::Host;
    gpu.aovs = options.aovs;
    gpu.timeLimitSeconds = options.timeLimitSeconds;
    gpu.cancel = &interrupt.token();
    gpu.onProgress = options.onProgress;
    gpu.showProgress = options.showProgress;
    Result<cuda::GpuRenderOutput> rendered = cuda::renderOnGpu(scene, options.settings, gpu);
    if (!rendered) return reportError(rendered.error().message);
    out.image = std::move(rendered.value().image);
    out.stats = std::move(rendered.value().stats);
    out.completion = rendered.value().completion;
    out.samplesAll = rendered.value().samplesAll;
    out.samplesMost = rendered.value().samplesMost;
  } else {
    options.cancel = &interrupt.token();
    Result<RenderOutput> rendered = render(scene, options);
    if (!rendered) return reportError(rendered.error().message);
    out = std::move(rendered.value());
    out.stats.set("device", std::string("cpu"));
  }
  options.resume = nullptr;
  checkpoint.reset();  // its sums are in `out` now

  ImageMetadata meta = renderMetadata(scene, options, out);
  meta.attributes.emplace_back("penumbra:command_line", commandLine());
  meta.attributes.emplace_back("penumbra:scene_hash", fileHash(a.scene.file));
  meta.attributes.emplace_back("penumbra:device", a.device);
  DisplayOptions display;
  display.exposure = options.settings.exposure;
  display.toneMap = options.settings.toneMap;
  display.exrFullFloat = a.exrFloat;
  if (Status s = writeImage(a.output, out.image, meta, display); !s) return reportError(s.message());
  // After the image, so that a checkpoint never stands beside an older image than its own.
  const std::filesystem::path checkpointFile = checkpointFileFor(a.output);
  if (out.state) {
    if (Status s = writeCheckpoint(checkpointFile, RenderCheckpoint{identity, std::move(*out.state)}); !s)
      return reportError(s.message());
    out.state.reset();
    out.stats.set("output.checkpoint", checkpointFile.string());
  } else {
    // This image has none (it is complete, or cannot be continued); an older one beside it would only mislead.
    std::error_code ignored;
    std::filesystem::remove(checkpointFile, ignored);
  }

  out.stats.set("scene.file", a.scene.file);
  out.stats.set("output.file", a.output);
  if (!a.statsFile.empty()) {
    if (Status s = writeTextAtomically(a.statsFile, out.stats.toJson()); !s) return reportError(s.message());
  }
  if (verbose) fmt::print("{}", out.stats.summary());
  const double totalSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.quiet || out.partial())
    fmt::print("{}\n", summaryLine(a.output, out.image, options.settings, out, totalSeconds));
  if (out.partial()) {
    if (out.stats.find("output.checkpoint"))
      fmt::print("wrote the checkpoint {}; the same command with --resume {} continues it\n", checkpointFile.string(),
                 checkpointFile.string());
    else if (a.device == "cuda")
      fmt::print("no checkpoint: a --device cuda render cannot be continued\n");
    else
      fmt::print("no checkpoint: this render takes every sample of a tile at once (adaptive sampling, or a film too "
                 "large to keep between passes), so it cannot be continued\n");
  }
  return out.completion == Completion::Cancelled ? kExitInterrupted : kExitSuccess;
}

}  // namespace

Runner addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  const RenderSettings defaults;
  const auto note = [](std::string text, const auto& value) { return fmt::format("{} [default: {}]", text, value); };
  CLI::App* cmd = app.add_subcommand("render", "Render a scene to an image");
  cmd->footer(
      "Defaults in brackets are the built-in ones: the scene's \"render\" section overrides them, and the flags "
      "override the scene. Exit status: 0 success, 1 bad input, 2 usage, 130 interrupted (the image of the "
      "samples done is written, marked partial, with a checkpoint beside it that --resume continues).");
  addSceneOptions(*cmd, args->scene);
  cmd->add_option("-o,--output", args->output,
                  "Output image; the format follows the extension: .exr (linear), .png/.jpg (sRGB, tone-mapped), .hdr, "
                  ".pfm")
      ->required();
  cmd->add_option("--integrator", args->integrator,
                  note("raycast (direct light), whitted (mirrors, glass), path (the reference), radiosity (the "
                       "radiosity solution, B/pi) or hybrid (radiosity's indirect diffuse + Whitted)",
                       defaults.integrator))
      ->check(CLI::IsMember({"raycast", "whitted", "path", "radiosity", "hybrid"}));
  cmd->add_option("--spp", args->spp, note("Samples per pixel (stratified: rounded up to a square)", defaults.spp))
      ->check(within(limits::kSpp));
  cmd->add_option("--max-depth", args->maxDepth, note("Bounces: 0 shows only what primary rays see", defaults.maxDepth))
      ->check(within(limits::kMaxDepth));
  cmd->add_option("--min-weight", args->minWeight,
                  note("Ray-tree branches below this throughput are not traced", defaults.minWeight))
      ->check(within(limits::kMinWeight));
  cmd->add_option("--adaptive", args->adaptive,
                  note("whitted: pixels whose samples' contrast exceeds THRESHOLD get up to 4x the samples; 0 = off",
                       defaults.adaptiveThreshold))
      ->check(within(limits::kAdaptive));
  cmd->add_option("--sampler", args->sampler,
                  note("Where pixel samples' numbers come from: " + settingNameList<SamplerKind>(" or "),
                       "path: sobol, others: stratified"))
      ->check(oneOf<SamplerKind>());
  cmd->add_option("--fresnel", args->fresnel,
                  note("whitted: " + settingNameList<FresnelMode>(" or ") + " Fresnel weights", settingName(defaults.fresnel)))
      ->check(oneOf<FresnelMode>());
  cmd->add_option("--ambient", args->ambient,
                  note("whitted: ambient radiance times the diffuse reflectance", defaults.ambient))
      ->check(within(limits::kAmbient));
  cmd->add_option("--light-samples", args->lightSamples,
                  note("Shadow rays towards area lights per shading point", defaults.lightSamples))
      ->check(within(limits::kLightSamples));
  cmd->add_option("--seed", args->seed, note("Seed of every random choice", defaults.seed))->check(within(limits::kSeed));
  cmd->add_option("--crop", args->crop,
                  "Render only this window of the full frame, in pixels, [X0, X1) x [Y0, Y1); the image is the window, "
                  "equal to that part of the full render")
      ->type_name("X0,Y0,X1,Y1");
  cmd->add_option("--time-limit", args->timeLimit,
                  "Stop at the end of the sample pass that reaches SECONDS of rendering and write what is done, "
                  "marked partial [default: 0, no limit]")
      ->check(within(kTimeLimit));
  cmd->add_option("--aov", args->aovs,
                  "Extra layers, comma-separated: " + AovSet::names() +
                      "; in an .exr as more channels, otherwise as files beside the image (docs/outputs.md)")
      ->type_name("LIST");
  cmd->add_option("--threads", args->threads, note("Worker threads; 0 uses every core", args->threads))
      ->check(CLI::Range(0, 4096));
  cmd->add_option("--device", args->device, note("cpu or cuda", args->device))->check(CLI::IsMember({"cpu", "cuda"}));
  cmd->add_option("--gpus", args->gpus,
                  "--device cuda: share the image's rows over this many GPUs (0: every visible one; "
                  "CUDA_VISIBLE_DEVICES chooses which) [default: 0]")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--resume", args->resume,
                  "Continue the render stopped early whose checkpoint (OUT.penumbra-checkpoint) this is, to the image "
                  "an uninterrupted render makes; give the same scene and flags as the stopped render")
      ->type_name("CHECKPOINT");
  cmd->add_option("--stats", args->statsFile, "Write the run's figures as JSON to this file (.json)");
  cmd->add_option("--exposure", args->exposure, note("Exposure in stops for .png/.jpg", defaults.exposure))
      ->check(within(limits::kExposure));
  cmd->add_option("--tonemap", args->toneMap, note("Tone mapping for .png/.jpg", settingName(defaults.toneMap)))
      ->check(oneOf<ToneMap>());
  cmd->add_flag("--exr-float", args->exrFloat, "Write 32-bit float EXR instead of half");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar and no summary line");
  return [args](bool verbose) { return runRender(*args, verbose); };
}

}  // namespace penumbra::cli
