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
#include "engine/scene_loader.h"
#include "radiosity/display.h"
#include "radiosity/pipeline.h"
#include "tools/penumbra/commands.h"

namespace penumbra::cli {
namespace {

struct RadiosityArgs {
  std::string scene;
  std::optional<std::string> formFactors;
  std::optional<std::string> solver;
  std::string device = "cpu";
  std::optional<double> tolerance;
  std::optional<int> maxIterations;
  std::optional<double> maxElementArea;
  std::optional<double> maxElementEdge;
  std::optional<int> hemicubeResolution;
  std::optional<int> raycastSamples;
  std::optional<std::uint64_t> seed;
  std::string reportFile;
  std::string patchesFile;
  std::string matrixFile;
  std::string imageFile;
  std::string statsFile;
  bool quiet = false;
};

void applyOverrides(const RadiosityArgs& a, RadiositySettings& s) {
  if (a.formFactors) s.formFactors = *a.formFactors;
  if (a.solver) s.solver = *a.solver;
  if (a.tolerance) s.tolerance = *a.tolerance;
  if (a.maxIterations) s.maxIterations = *a.maxIterations;
  if (a.maxElementArea) s.maxElementArea = *a.maxElementArea;
  if (a.maxElementEdge) s.maxElementEdge = *a.maxElementEdge;
  if (a.hemicubeResolution) s.hemicubeResolution = *a.hemicubeResolution;
  if (a.raycastSamples) s.raycastSamples = *a.raycastSamples;
}

int runRadiosity(const RadiosityArgs& a) {
  if (a.device == "cuda")
    return reportError("--device cuda: the GPU radiosity solver is not part of this build yet; use --device cpu");

  Diagnostics diagnostics;
  Result<Scene> loaded = loadScene(a.scene, diagnostics);
  if (!loaded) {
    diagnostics.flush();
    return reportError(loaded.error().message);
  }
  Scene& scene = loaded.value();

  RadiosityOptions options;
  options.settings = scene.radiosity;
  applyOverrides(a, options.settings);
  options.seed = a.seed.value_or(scene.render.seed);
  options.keepMatrix = !a.matrixFile.empty();
  options.measureBandwidth = true;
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
    // Southwell's ambient term stands in for the light not yet shot.
    const std::vector<DVec3> shown = displayRadiosity(r.system, r.solution);
    const Image image = renderRadiosityImage(r.mesh, vertexRadiosity(r.mesh, shown), scene.camera);
    ImageMetadata meta;
    meta.scene = std::filesystem::path(a.scene).filename().string();
    meta.integrator = "radiosity (z-buffer display)";
    meta.seed = options.seed;
    if (Status s = writeImage(a.imageFile, image, meta); !s) return reportError(s.message());
    r.stats.set("output.file", a.imageFile);
  }
  r.stats.set("scene.file", a.scene);
  if (!a.statsFile.empty())
    if (Status s = writeTextAtomically(a.statsFile, r.stats.toJson()); !s) return reportError(s.message());
  if (!a.quiet) fmt::print("{}", r.stats.summary());
  fmt::print("solved {} elements with {} form factors and {}: {} iterations, relative residual {:.3g}{}\n",
             r.mesh.size(), options.settings.formFactors, options.settings.solver, r.solution.iterations,
             r.solution.residual, r.solution.converged ? "" : " (not converged)");
  return 0;
}

}  // namespace

Runner addRadiosityCommand(CLI::App& app) {
  auto args = std::make_shared<RadiosityArgs>();
  CLI::App* cmd = app.add_subcommand("radiosity", "Solve the radiosity equation of a scene's diffuse surfaces");
  cmd->add_option("scene", args->scene, "Scene file (penumbra/1 JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--form-factors", args->formFactors, "Form-factor method")
      ->check(CLI::IsMember({"hemicube", "raycast", "analytic"}));
  cmd->add_option("--solver", args->solver, "Linear solver")->check(CLI::IsMember({"jacobi", "gauss-seidel", "southwell"}));
  cmd->add_option("--device", args->device, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}));
  cmd->add_option("--tolerance", args->tolerance, "Stop at this relative residual ||B - E - rho F B|| / ||B||")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-iterations", args->maxIterations, "Stop after this many iterations (with a warning)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-element-area", args->maxElementArea, "Split patches into elements of at most this area (scene units^2; 0: no limit)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-element-edge", args->maxElementEdge, "Split patches into elements of at most this edge length (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--hemicube-resolution", args->hemicubeResolution, "Pixels along the hemicube's top face (even)")
      ->check(CLI::Range(2, 8192));
  cmd->add_option("--raycast-samples", args->raycastSamples, "Sample pairs per element pair (raycast); visibility rays per point (analytic)")
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--seed", args->seed, "Seed of every random choice (default: the scene's render seed)");
  cmd->add_option("--report", args->reportFile, "Write one CSV row per iteration: iteration,residual,unshot,seconds");
  cmd->add_option("--patches", args->patchesFile, "Write one CSV row per element: id,area,cx,cy,cz,nx,ny,nz,rho_*,e_*,b_*");
  cmd->add_option("--matrix", args->matrixFile, "Write the nonzero form factors as CSV: i,j,f");
  cmd->add_option("-o,--output", args->imageFile, "Write the solution as the camera sees it (radiance B/pi, Gouraud-shaded); the format follows the extension");
  cmd->add_option("--stats", args->statsFile, "Write the run's figures as JSON to this file");
  cmd->add_flag("-q,--quiet", args->quiet, "No summary");
  return [args] { return runRadiosity(*args); };
}

}  // namespace penumbra::cli
