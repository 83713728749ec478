// `penumbra radiosity SCENE`: mesh, form factors, solve; write the CSV files,
// the figures and the image. Flags override the scene's radiosity section.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "engine/atomic_file.h"
#include "engine/diagnostics.h"
#include "engine/image_io.h"
#include "engine/progress.h"
#include "engine/scene_loader.h"
#include "radiosity/display.h"
#include "radiosity/gpu_solver.h"
#include "radiosity/pipeline.h"
#include "radiosity/render_integrators.h"
#include "tools/penumbra/cli_support.h"
#include "tools/penumbra/commands.h"
#include "tools/penumbra/interrupt.h"

namespace penumbra::cli {
namespace {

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

int runRadiosity(const RadiosityArgs& a, bool verbose) {
  if (Status s = checkOutputs({{a.reportFile, "--report", OutputKind::Csv},
                               {a.patchesFile, "--patches", OutputKind::Csv},
                               {a.matrixFile, "--matrix", OutputKind::Csv},
                               {a.imageFile, "-o", OutputKind::Image},
                               {a.statsFile, "--stats", OutputKind::Json}});
      !s)
    return reportError(s.message());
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
  const InterruptScope interrupt;
  options.cancel = &interrupt.token();
  Result<RadiosityResult> solved = solveRadiosity(scene, options, diagnostics);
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
    if (r.solution.cancelled) meta.attributes.emplace_back("penumbra:partial", "interrupted");
    meta.seed = scene.render.seed;
    meta.spp = scene.render.spp;
    DisplayOptions display;
    display.exposure = scene.render.exposure;
    display.toneMap = scene.render.toneMap;
    if (Status s = writeImage(a.imageFile, image, meta, display); !s) return reportError(s.message());
    r.stats.set("output.file", a.imageFile);
  }
  r.stats.set("scene.file", a.scene.file);
  if (r.solution.cancelled) r.stats.set("solver.partial", std::string("interrupted"));
  if (!a.statsFile.empty())
    if (Status s = writeTextAtomically(a.statsFile, r.stats.toJson()); !s) return reportError(s.message());
  if (verbose) fmt::print("{}", r.stats.summary());
  const char* ending = r.solution.cancelled ? " (interrupted: the files hold this iterate)"
                      : r.solution.converged  ? ""
                                              : " (not converged)";
  // The hierarchical solver has its own link factors: --form-factors does not apply to it.
  const std::string method = options.settings.solver == SolverKind::Hierarchical
                                 ? fmt::format("{} hierarchical links", r.stats.number("hierarchical.links"))
                                 : fmt::format("{} form factors", settingName(options.settings.formFactors));
  if (!a.quiet || r.solution.cancelled)
    fmt::print("solved {} elements with {} and {}: {} iterations, relative residual {:.3g}{}\n", r.mesh.size(),
               method, settingName(options.settings.solver), r.solution.iterations, r.solution.residual, ending);
  if (a.device == "cuda")
    if (const Stats::Value* exchange = r.stats.find("gpu.exchange"))
      fmt::print("on {} GPU(s), F in {}; B blocks exchanged by {}\n", std::int64_t(r.stats.number("gpu.count")),
                 a.matrixPrecision, std::get<std::string>(*exchange));
  return r.solution.cancelled ? kExitInterrupted : kExitSuccess;
}

}  // namespace

Runner addRadiosityCommand(CLI::App& app) {
  auto args = std::make_shared<RadiosityArgs>();
  CLI::App* cmd = app.add_subcommand("radiosity", "Solve the radiosity equation of a scene's diffuse surfaces");
  cmd->footer(
      "Defaults in brackets are the built-in ones: the scene's \"radiosity\" section overrides them, and the flags "
      "override the scene. Exit status: 0 success, 1 bad input, 2 usage, 130 interrupted.");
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
  return [args](bool verbose) { return runRadiosity(*args, verbose); };
}

}  // namespace penumbra::cli
