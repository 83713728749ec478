// `penumbra radiosity SCENE`: mesh, form factors, solve; write the CSV files,
// the figures and the image. Flags override the scene's radiosity section.
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include "engine/atomic_file.h"
#include "engine/diagnostics.h"
#include "engine/image_io.h"
#include "engine/progress.h"
#include "engine/scene_loader.h"
#include "radiosity/checkpoint.h"
#include "radiosity/display.h"
#include "radiosity/gpu_solver.h"
#include "radiosity/pipeline.h"
#include "radiosity/render_integrators.h"
#include "tools/penumbra/cli_support.h"
#include "tools/penumbra/commands.h"
#include "tools/penumbra/interrupt.h"

namespace penumbra::cli {
namespace {

// Not scene settings, so not in engine/settings_limits.h: a week of solving.
constexpr RealLimit kSolveTimeLimit{"--time-limit", "seconds after which the current iteration is the last", 0.0,
                                    7 * 24 * 3600.0};
constexpr RealLimit kCheckpointEvery{"--checkpoint-every", "seconds between checkpoints during the solve; 0: none",
                                     0.0, 7 * 24 * 3600.0};

struct RadiosityArgs {
  SceneArgs scene;
  std::optional<std::string> formFactors;
  std::optional<std::string> solver;
  std::string device = "cpu";
  std::string matrixPrecision = "float";
  int gpus = 0;
  int residualEvery = 4;
  std::optional<double> tolerance;
  std::optional<int> maxIterations;
  std::optional<double> maxElementArea;
  std::optional<double> maxElementEdge;
  std::optional<double> tessellationTolerance;
  std::optional<int> hemicubeResolution;
  std::optional<double> hemicubeSubdivide;
  std::optional<int> raycastSamples;
  std::optional<std::int64_t> seed;
  std::optional<double> adaptiveThreshold;
  std::optional<int> adaptivePasses;
  std::optional<int> maxElements;
  std::string reportFile;
  std::string patchesFile;
  std::string matrixFile;
  std::string imageFile;
  std::string statsFile;
  bool quiet = false;
  double timeLimit = 0.0;
  double checkpointEvery = 60.0;
  bool checkpointEveryGiven = false;
  std::string resume;  // --resume CHECKPOINT
};

void applyOverrides(const RadiosityArgs& a, RadiositySettings& s) {
  if (a.formFactors) s.formFactors = parseChecked<FormFactorKind>(*a.formFactors);
  if (a.solver) s.solver = parseChecked<SolverKind>(*a.solver);
  if (a.tolerance) s.tolerance = *a.tolerance;
  if (a.maxIterations) s.maxIterations = *a.maxIterations;
  if (a.maxElementArea) s.maxElementArea = *a.maxElementArea;
  if (a.maxElementEdge) s.maxElementEdge = *a.maxElementEdge;
  if (a.tessellationTolerance) s.tessellationTolerance = *a.tessellationTolerance;
  if (a.hemicubeResolution) s.hemicubeResolution = *a.hemicubeResolution;
  if (a.hemicubeSubdivide) s.hemicubeSubdivide = *a.hemicubeSubdivide;
  if (a.raycastSamples) s.raycastSamples = *a.raycastSamples;
  if (a.adaptiveThreshold) s.adaptiveThreshold = *a.adaptiveThreshold;
  if (a.adaptivePasses) s.adaptivePasses = *a.adaptivePasses;
  if (a.maxElements) s.maxElements = *a.maxElements;
}

/// The file the solve's checkpoint goes to: beside the first output asked
/// for, of -o, --patches, --report and --stats; none without outputs.
std::filesystem::path checkpointFile(const RadiosityArgs& a) {
  for (const std::string* output : {&a.imageFile, &a.patchesFile, &a.reportFile, &a.statsFile})
    if (!output->empty()) return checkpointBeside(*output);
  return {};
}

/// What the solve's identity (radiosity/checkpoint.h) lacks: the scene text
/// and the command line's changes to it.
CheckpointIdentity commandIdentity(const RadiosityArgs& a, const RadiosityOptions& options) {
  CheckpointIdentity id = radiosityIdentity(options.settings, options.seed);
  id.emplace_back("scene_hash", fileHash(a.scene.file));
  std::string sets;
  for (const std::string& set : a.scene.sets) sets += (sets.empty() ? "" : " ") + set;
  id.emplace_back("set", sets.empty() ? "none" : sets);
  return id;
}

/// Whether this solve can write and continue checkpoints (radiosity/pipeline.h, RadiosityOptions::start).
bool checkpointable(const RadiosityOptions& options) {
  return options.device == "cpu" && options.settings.adaptiveThreshold <= 0.0;
}

/// For tests that must stop a solve at a chosen iteration: the environment's
/// PENUMBRA_TEST_INTERRUPT_AFTER_ITERATIONS=K sends this process SIGINT once
/// iteration K is reported, through the same path as a user's Ctrl-C.
std::optional<int> testInterruptIteration() {
  const char* after = std::getenv("PENUMBRA_TEST_INTERRUPT_AFTER_ITERATIONS");
  if (!after || *after == '\0') return std::nullopt;
  return int(std::strtol(after, nullptr, 10));
}

int runRadiosity(const RadiosityArgs& a, bool verbose) {
  const auto commandStart = std::chrono::steady_clock::now();
  if (Status s = checkOutputs({{a.reportFile, "--report", OutputKind::Csv},
                               {a.patchesFile, "--patches", OutputKind::Csv},
                               {a.matrixFile, "--matrix", OutputKind::Csv},
                               {a.imageFile, "-o", OutputKind::Image},
                               {a.statsFile, "--stats", OutputKind::Json}});
      !s)
    return reportError(s.message());
  std::optional<RadiosityCheckpoint> checkpoint;
  if (!a.resume.empty()) {
    Result<RadiosityCheckpoint> read = readRadiosityCheckpoint(a.resume);
    if (!read) return reportError("--resume " + read.error().message);
    checkpoint = std::move(read.value());
  }
  // A solve can run for minutes: a warning is worth seeing when it arises.
  Diagnostics diagnostics(Diagnostics::Reporting::AsTheyArise);
  Result<Scene> loaded = loadScene(a.scene, diagnostics);
  if (!loaded) {
    diagnostics.flush();
    return reportError(loaded.error().message);
  }
  Scene& scene = loaded.value();

  RadiosityOptions options;
  options.settings = scene.radiosity;
  applyOverrides(a, options.settings);
  options.seed = a.seed ? std::uint64_t(*a.seed) : scene.render.seed;
  options.keepMatrix = !a.matrixFile.empty();
  options.measureBandwidth = true;
  options.showProgress = !a.quiet && Progress::stderrIsTerminal();
  options.device = a.device;
  options.gpu.precision = parseMatrixPrecision(a.matrixPrecision).value_or(cuda::MatrixPrecision::Float);
  options.gpu.gpus = a.gpus;
  options.gpu.residualEvery = a.residualEvery;
  const CheckpointIdentity identity = commandIdentity(a, options);
  if (checkpoint) {
    if (Status s = checkSameSolve(checkpoint->identity, identity); !s)
      return reportError(fmt::format("--resume '{}': {}", a.resume, s.message()));
    if (options.settings.solver == SolverKind::Hierarchical)
      options.hierarchicalStart = &checkpoint->hierarchical;
    else
      options.start = &checkpoint->state;
  }
  const std::filesystem::path checkpointPath = checkpointFile(a);
  const bool keepsCheckpoints = !checkpointPath.empty() && checkpointable(options);
  if (a.checkpointEveryGiven && a.checkpointEvery > 0.0 && checkpointPath.empty())
    return reportError("--checkpoint-every: the checkpoint is written beside the first output (-o, --patches, "
                       "--report or --stats); give one of them");

  const InterruptScope interrupt;
  options.cancel = &interrupt.token();
  const std::optional<int> interruptAt = testInterruptIteration();
  bool timeUp = false;
  options.onIteration = [&](const IterationReport& report) {
    if (interruptAt && report.iteration >= *interruptAt && InterruptScope::signalReceived() == 0) std::raise(SIGINT);
    if (a.timeLimit > 0.0 && !timeUp &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - commandStart).count() >= a.timeLimit) {
      timeUp = true;
      interrupt.requestStop();
    }
  };
  auto lastCheckpoint = std::chrono::steady_clock::now();
  bool checkpointFailed = false;
  // Asked for explicitly where the solve cannot keep checkpoints: the pipeline refuses it with the reason.
  const auto periodically = [&](const auto& state) {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - lastCheckpoint).count() < a.checkpointEvery) return;
    lastCheckpoint = now;
    Status s;
    if constexpr (std::is_same_v<std::decay_t<decltype(state)>, HierarchicalState>)
      s = writeRadiosityCheckpoint(checkpointPath, identity, state);
    else
      s = writeRadiosityCheckpoint(checkpointPath, identity, options.settings.solver, state);
    // The solve goes on; the final write reports a failure as an error.
    if (!s && !checkpointFailed) diagnostics.warn("checkpoint", s.message() + " (the solve goes on)");
    checkpointFailed = !s;
  };
  const bool hierarchical = options.settings.solver == SolverKind::Hierarchical;
  // The final checkpoint of a hierarchical solve comes from its last state, which only onState keeps.
  if (keepsCheckpoints && hierarchical)
    options.onHierarchicalState = [&](const HierarchicalState& state) {
      if (a.checkpointEvery > 0.0) periodically(state);
    };
  else if ((keepsCheckpoints || a.checkpointEveryGiven) && a.checkpointEvery > 0.0)
    options.onState = [&](const SolveStateView& state) { periodically(state); };
  Result<RadiosityResult> solved = solveRadiosity(scene, options, diagnostics);
  options.start = nullptr;
  options.hierarchicalStart = nullptr;
  checkpoint.reset();
  diagnostics.flush();
  if (!solved) return reportError(solved.error().message);
  RadiosityResult& r = solved.value();

  if (!a.reportFile.empty())
    if (Status s = writeTextAtomically(a.reportFile, reportCsv(r.solution)); !s) return reportError(s.message());
  if (!a.patchesFile.empty())
    if (Status s = writeTextAtomically(a.patchesFile, patchesCsv(r.mesh, r.system, r.solution.radiosity)); !s)
      return reportError(s.message());
  if (!a.matrixFile.empty())
    if (Status s = writeTextAtomically(a.matrixFile, matrixCsv(*r.formFactors)); !s) return reportError(s.message());

  if (!a.imageFile.empty()) {
    // The same image as `penumbra render --integrator radiosity`: render()
    // with the scene's render settings, over this solution (not owned here).
    RenderOptions renderOptions;
    renderOptions.settings = scene.render;
    renderOptions.showProgress = options.showProgress;
    Result<RenderOutput> shown = renderRadiositySolution(scene, SharedRadiosity(&r, [](const RadiosityResult*) {}), renderOptions);
    if (!shown) return reportError(shown.error().message);
    const Image& image = shown->image;
    r.stats.set("display.seconds", shown->stats.number("render.seconds"));
    ImageMetadata meta;
    meta.scene = std::filesystem::path(a.scene.file).filename().string();
    meta.attributes.emplace_back("penumbra:command_line", commandLine());
    meta.attributes.emplace_back("penumbra:scene_hash", fileHash(a.scene.file));
    meta.integrator = "radiosity";
    if (r.solution.cancelled) meta.attributes.emplace_back("penumbra:partial", timeUp ? "time limit" : "interrupted");
    meta.seed = scene.render.seed;
    meta.spp = scene.render.spp;
    DisplayOptions display;
    display.exposure = scene.render.exposure;
    display.toneMap = scene.render.toneMap;
    if (Status s = writeImage(a.imageFile, image, meta, display); !s) return reportError(s.message());
    r.stats.set("output.file", a.imageFile);
  }
  // After the outputs, so that a checkpoint never stands beside older outputs than its own.
  if (keepsCheckpoints) {
    if (r.solution.converged) {
      // Nothing is left to continue; an older one beside the outputs would only mislead.
      std::error_code ignored;
      std::filesystem::remove(checkpointPath, ignored);
    } else {
      const Status s = r.hierarchicalState
                           ? writeRadiosityCheckpoint(checkpointPath, identity, *r.hierarchicalState)
                           : writeRadiosityCheckpoint(checkpointPath, identity, options.settings.solver,
                                                      stateOf(r.solution));
      if (!s) return reportError(s.message());
      r.stats.set("output.checkpoint", checkpointPath.string());
    }
  }
  r.stats.set("scene.file", a.scene.file);
  if (r.solution.cancelled) r.stats.set("solver.partial", std::string(timeUp ? "time limit" : "interrupted"));
  if (!a.statsFile.empty())
    if (Status s = writeTextAtomically(a.statsFile, r.stats.toJson()); !s) return reportError(s.message());
  if (verbose) fmt::print("{}", r.stats.summary());
  const bool interrupted = r.solution.cancelled && InterruptScope::signalReceived() != 0;
  const char* ending = interrupted            ? " (interrupted: the files hold this iterate)"
                       : r.solution.cancelled ? " (time limit: the files hold this iterate)"
                      : r.solution.converged  ? ""
                                              : " (not converged)";
  // The hierarchical solver has its own link factors: --form-factors does not apply to it.
  const std::string method = options.settings.solver == SolverKind::Hierarchical
                                 ? fmt::format("{} hierarchical links", r.stats.number("hierarchical.links"))
                                 : fmt::format("{} form factors", settingName(options.settings.formFactors));
  if (!a.quiet || r.solution.cancelled)
    fmt::print("solved {} elements with {} and {}: {} iterations, relative residual {:.3g}{}\n", r.mesh.size(),
               method, settingName(options.settings.solver), r.solution.iterations, r.solution.residual, ending);
  if (r.stats.find("output.checkpoint") && (!a.quiet || r.solution.cancelled))
    fmt::print("wrote the checkpoint {}; the same command with --resume {} continues it\n", checkpointPath.string(),
               checkpointPath.string());
  if (a.device == "cuda")
    if (const Stats::Value* exchange = r.stats.find("gpu.exchange"))
      fmt::print("on {} GPU(s), F in {}; B blocks exchanged by {}\n", std::int64_t(r.stats.number("gpu.count")),
                 a.matrixPrecision, std::get<std::string>(*exchange));
  return interrupted ? kExitInterrupted : kExitSuccess;
}

}  // namespace

Runner addRadiosityCommand(CLI::App& app) {
  auto args = std::make_shared<RadiosityArgs>();
  CLI::App* cmd = app.add_subcommand("radiosity", "Solve the radiosity equation of a scene's diffuse surfaces");
  cmd->footer(
      "Defaults in brackets are the built-in ones: the scene's \"radiosity\" section overrides them, and the flags "
      "override the scene. Exit status: 0 success (also when --time-limit stopped the solve), 1 bad input, 2 usage, 130 "
      "interrupted (the outputs hold the last iterate, with a checkpoint beside them that --resume continues).");
  addSceneOptions(*cmd, args->scene);
  const RadiositySettings d;
  const auto note = [](std::string text, const auto& value) { return fmt::format("{} [default: {}]", text, value); };
  using namespace limits;
  cmd->add_option("--form-factors", args->formFactors,
                  note("Form-factor method: " + settingNameList<FormFactorKind>(" or "), settingName(d.formFactors)))
      ->check(oneOf<FormFactorKind>());
  cmd->add_option("--solver", args->solver,
                  note("Linear solver: " + settingNameList<SolverKind>(" or "), settingName(d.solver)))
      ->check(oneOf<SolverKind>());
  cmd->add_option("--device", args->device,
                  note("cpu or cuda (cuda: the Jacobi solve on the GPUs, and the raycast method's visibility rays)",
                       args->device))
      ->check(CLI::IsMember({"cpu", "cuda"}));
  cmd->add_option("--matrix-precision", args->matrixPrecision,
                  note("How F is stored on the GPU: float, half or bf16", args->matrixPrecision))
      ->check(CLI::IsMember({"float", "half", "bf16"}));
  cmd->add_option("--gpus", args->gpus, note("Split the rows of F over this many GPUs (0: every visible one)", args->gpus))
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--residual-every", args->residualEvery,
                  note("--device cuda: compute the residual (one --report row) every K iterations", args->residualEvery))
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--tolerance", args->tolerance,
                  note("Stop at this relative residual ||B - E - rho F B|| / ||B||", d.tolerance))
      ->check(within(kTolerance));
  cmd->add_option("--max-iterations", args->maxIterations,
                  note("Stop after this many iterations (with a warning)", d.maxIterations))
      ->check(within(kMaxIterations));
  cmd->add_option("--max-element-area", args->maxElementArea,
                  note("Split patches into elements of at most this area (scene units^2; 0: no limit)", d.maxElementArea))
      ->check(within(kMaxElementArea));
  cmd->add_option("--max-element-edge", args->maxElementEdge,
                  note("Split patches into elements of at most this edge length (0: no limit)", d.maxElementEdge))
      ->check(within(kMaxElementEdge));
  cmd->add_option("--tessellation-tolerance", args->tessellationTolerance,
                  note("Mesh analytic shapes and CSG solids into facets within this distance of the surface (0: 1% of "
                       "each solid's size)",
                       d.tessellationTolerance))
      ->check(within(kTessellationTolerance));
  cmd->add_option("--hemicube-resolution", args->hemicubeResolution,
                  note("Pixels along the hemicube's top face (even)", d.hemicubeResolution))
      ->check(within(kHemicubeResolution));
  cmd->add_option("--hemicube-subdivide", args->hemicubeSubdivide,
                  note("Hemicube: split elements wider than this times the distance to their nearest patches (0: off)",
                       d.hemicubeSubdivide))
      ->check(within(kHemicubeSubdivide));
  cmd->add_option("--raycast-samples", args->raycastSamples,
                  note("Sample pairs per element pair (raycast); visibility rays per point (analytic)", d.raycastSamples))
      ->check(within(kRaycastSamples));
  cmd->add_option("--seed", args->seed, "Seed of every random choice [default: the scene's render.seed]")
      ->check(within(kSeed));
  cmd->add_option("--adaptive-threshold", args->adaptiveThreshold,
                  note("Split elements whose radiosity differs from a neighbour's by more than this times the mean "
                       "reflected radiosity, and solve again (0: off)",
                       d.adaptiveThreshold))
      ->check(within(kAdaptiveThreshold));
  cmd->add_option("--adaptive-passes", args->adaptivePasses,
                  note("Adaptive split-and-solve passes after the first solve", d.adaptivePasses))
      ->check(within(kAdaptivePasses));
  cmd->add_option("--max-elements", args->maxElements,
                  note("Adaptive subdivision splits no more beyond this many elements", d.maxElements))
      ->check(within(kMaxElements));
  cmd->add_option("--report", args->reportFile, "Write one CSV row per iteration: iteration,residual,unshot,seconds");
  cmd->add_option("--patches", args->patchesFile, "Write one CSV row per element: id,area,cx,cy,cz,nx,ny,nz,rho_*,e_*,b_*");
  cmd->add_option("--matrix", args->matrixFile, "Write the nonzero form factors as CSV: i,j,f");
  cmd->add_option("-o,--output", args->imageFile, "Write the solution as the camera sees it (radiance B/pi, Gouraud-shaded); the format follows the extension");
  cmd->add_option("--stats", args->statsFile, "Write the run's figures as JSON to this file (.json)");
  cmd->add_flag("-q,--quiet", args->quiet, "No summary line and no progress display");
  cmd->add_option("--time-limit", args->timeLimit,
                  "Seconds after which the current iteration is the last (counted from the start; the form factors "
                  "are finished first); the outputs then hold that iterate, marked partial, and a checkpoint is "
                  "written [default: none]")
      ->check(within(kSolveTimeLimit));
  cmd->add_option_function<double>(
         "--checkpoint-every",
         [args](double seconds) {
           args->checkpointEvery = seconds;
           args->checkpointEveryGiven = true;
         },
         note("Write the solve's state to OUTPUT.penumbra-checkpoint (beside the first of -o, --patches, --report, "
              "--stats) every this many seconds; 0: only when the solve stops early",
              args->checkpointEvery))
      ->check(within(kCheckpointEvery));
  cmd->add_option("--resume", args->resume,
                  "Continue the solve whose checkpoint this is (OUTPUT.penumbra-checkpoint), to the solution an "
                  "uninterrupted solve reaches; the scene and the settings must be the same");
  return [args](bool verbose) { return runRadiosity(*args, verbose); };
}

}  // namespace penumbra::cli
