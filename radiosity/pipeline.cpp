#include "radiosity/pipeline.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/progress.h"
#include "engine/setting_names.h"
#include "engine/settings_limits.h"
#include "engine/status_line.h"
#include "radiosity/adaptive.h"
#include "radiosity/embree_visibility.h"
#include "radiosity/gpu_form_factors.h"
#include "radiosity/gpu_solver.h"
#include "radiosity/hemicube_subdivision.h"
#include "radiosity/hierarchical.h"
#include "radiosity/memory.h"
#include "radiosity/open_area.h"
#include "radiosity/solve_status.h"

namespace penumbra {
namespace {

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Result<Solution> runSolver(SolverKind solver, const RadiositySystem& system, const FormFactorMatrix& f,
                           const SolveOptions& options) {
  if (solver == SolverKind::Jacobi) return solveJacobi(system, f, options);
  if (solver == SolverKind::GaussSeidel) return solveGaussSeidel(system, f, options);
  DenseColumns columns(f);
  return solveSouthwell(system, columns, options);
}

/// The per-row checks: all that rows computed on demand can give.
void recordRowChecks(Stats& stats, const FormFactorChecks& c) {
  stats.set("form_factors.min_row_sum", c.minRowSum);
  stats.set("form_factors.max_row_sum", c.maxRowSum);
  stats.set("form_factors.rows_above_one", std::int64_t(c.rowsAboveOne));
  stats.set("form_factors.negative", std::int64_t(c.negative));
  stats.set("form_factors.not_finite", std::int64_t(c.notFinite));
}

/// The checks of a dense F: reciprocity needs pairs of rows, the count of nonzeros all of them.
void recordChecks(Stats& stats, const FormFactorChecks& c) {
  stats.set("form_factors.reciprocity_error", c.reciprocityError);
  recordRowChecks(stats, c);
  stats.set("form_factors.nonzero", std::int64_t(c.nonzero));
}

void recordCounters(Stats& stats, const FormFactorCounters& c, double seconds) {
  stats.set("form_factors.seconds", seconds);
  stats.set("form_factors.rays", std::int64_t(c.rays));
  if (c.rays > 0 && seconds > 0.0) stats.set("form_factors.rays_per_second", double(c.rays) / seconds);
  if (c.hemicubes > 0) {
    stats.set("form_factors.hemicubes", std::int64_t(c.hemicubes));
    if (seconds > 0.0) stats.set("form_factors.patches_per_second", double(c.hemicubes) / seconds);
  }
  if (c.pairsExact + c.pairsWeighted > 0) {
    stats.set("form_factors.pairs_exact", std::int64_t(c.pairsExact));
    stats.set("form_factors.pairs_visibility_weighted", std::int64_t(c.pairsWeighted));
  }
}

/// What the hemicube's error is on this mesh: its delta table's at this
/// resolution, the subdivision criterion's largest value, and the share of
/// the transferred power on which F_ij and F_ji disagree (exact factors are
/// reciprocal, so this is the point estimate's error, seen from both ends).
void recordHemicubeErrors(Stats& stats, const RadiositySettings& settings, const RadiosityMesh& mesh,
                          const FormFactorMatrix& f, std::span<const double> area) {
  stats.set("form_factors.hemicube_resolution", std::int64_t(settings.hemicubeResolution));
  stats.set("form_factors.hemicube_delta_error", std::abs(1.0 - hemicubeDeltaSum(settings.hemicubeResolution)));
  stats.set("form_factors.hemicube_subdivide", settings.hemicubeSubdivide);
  const std::vector<double> u = hemicubeUnreliability(mesh);
  stats.set("form_factors.hemicube_max_unreliability", u.empty() ? 0.0 : *std::max_element(u.begin(), u.end()));
  double differ = 0.0, total = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = i + 1; j < f.size(); ++j) {
      const double a = area[i] * f(i, j), b = area[j] * f(j, i);
      differ += std::abs(a - b);
      total += a + b;
    }
  stats.set("form_factors.hemicube_asymmetry", total > 0.0 ? differ / total : 0.0);
}

/// Negative or non-finite form factors are a bug in the method, never the scene's doing.
Status checkNoBadEntries(FormFactorKind method, const FormFactorChecks& c) {
  if (c.negative + c.notFinite == 0) return {};
  return Error{fmt::format("the {} form factors hold {} negative and {} NaN or infinite entries; this is a bug",
                           settingName(method), c.negative, c.notFinite)};
}

/// Everything the options ask for that can be refused before any work.
Status checkOptions(const RadiosityOptions& options) {
  if (Status s = validateSettings(options.settings); !s) return s;
  if (options.device != "cpu" && options.device != "cuda")
    return Error{"unknown device '" + options.device + "'; use cpu or cuda"};
  if (options.device == "cuda")
    if (Status s = checkGpuSolve(options.settings.solver, options.gpu); !s) return s;
  if (options.start || options.onState) {
    const char* what = options.start ? "continuing a solve (--resume)" : "checkpoints during the solve";
    if (options.settings.solver == SolverKind::Hierarchical)
      return Error{fmt::format("{} of --solver hierarchical takes RadiosityOptions::hierarchicalStart and "
                               "onHierarchicalState",
                               what)};
    if (options.device != "cpu") return Error{fmt::format("{} is a CPU feature for now; use --device cpu", what)};
    if (options.settings.adaptiveThreshold > 0.0 && !options.mesh)
      return Error{fmt::format("{} is not available with adaptive subdivision yet (radiosity.adaptive_threshold "
                               "above 0): each pass solves on a new mesh",
                               what)};
  }
  if (options.settings.solver == SolverKind::Hierarchical) {
    if (options.keepMatrix)
      return Error{"--solver hierarchical builds no form-factor matrix, which --matrix needs; use --solver "
                   "jacobi, gauss-seidel or southwell for it"};
    if (options.settings.adaptiveThreshold > 0.0 && !options.mesh)
      return Error{"--solver hierarchical refines its own elements; set radiosity.adaptive_threshold to 0 with it"};
  }
  return {};
}

/// The raycast method's visibility rays are traced on the GPU(s) (radiosity/gpu_form_factors.h).
bool raycastOnGpu(const RadiosityOptions& options) {
  return options.device == "cuda" && options.settings.formFactors == FormFactorKind::Raycast;
}

/// What both solves start from besides the mesh and its system: the BVH the
/// analytic and raycast methods see occluders through, and each element's
/// open fraction (radiosity/open_area.h).
struct Occlusion {
  std::unique_ptr<EmbreeVisibility> visibility;  // null for the hemicube and for raycast on the GPU
  std::vector<double> open;                      // empty when areas are not restricted
};

/// The mesh, its system and the mesh.* figures.
Status meshScene(const Scene& scene, const RadiosityOptions& options, Diagnostics& diagnostics,
                 RadiosityResult& result) {
  const auto start = std::chrono::steady_clock::now();
  result.mesh = options.mesh ? *options.mesh : meshForSolve(scene, options, diagnostics);
  result.system = makeSystem(result.mesh, scene);
  Stats& stats = result.stats;
  stats.set("mesh.seconds", since(start));
  stats.set("mesh.patches", std::int64_t(result.mesh.patches.size()));
  stats.set("mesh.elements", std::int64_t(result.mesh.size()));
  stats.set("mesh.vertices", std::int64_t(result.mesh.vertices.size()));
  if (result.mesh.size() == 0)
    return Error{"the scene has no surfaces radiosity can mesh (quads, polygons or triangle meshes)"};
  return {};
}

/// Where F lives while the system is solved.
enum class Storage { Dense, RowsOnDemand };

/// Dense when F of n elements fits in memory; otherwise rows on demand, or an
/// Error where the solve can not do without the dense F (every solver but
/// Southwell, and --matrix).
Result<Storage> chooseStorage(std::size_t n, const RadiosityOptions& options) {
  const double available = options.availableBytes ? *options.availableBytes : double(availableMemoryBytes().value_or(0));
  const Status fits = checkDenseFormFactorsFit(n, available);
  if (fits.ok()) return Storage::Dense;
  if (options.settings.solver == SolverKind::Southwell && !options.keepMatrix) return Storage::RowsOnDemand;
  const std::string why = options.keepMatrix ? " (--matrix needs the dense matrix)" : "";
  return Error{fits.message() + why};
}

Result<Occlusion> prepareOcclusion(const Scene& scene, const RadiosityOptions& options, const RadiosityMesh& mesh,
                                   Stats& stats) {
  Occlusion occlusion;
  const FormFactorKind method = options.settings.formFactors;
  if (method != FormFactorKind::Hemicube && !raycastOnGpu(options)) {
    const auto start = std::chrono::steady_clock::now();
    Result<std::unique_ptr<EmbreeVisibility>> built = EmbreeVisibility::build(scene);
    if (!built) return built.error();
    occlusion.visibility = std::move(built.value());
    stats.set("bvh.build_seconds", since(start));
  }
  // Elements partly inside solids solve for their open part; the hemicube's
  // centroid rows are point estimates that a buried share does not dilute.
  if (options.restrictToOpenArea && method != FormFactorKind::Hemicube) {
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<EmbreeVisibility> own;
    if (!occlusion.visibility) {
      Result<std::unique_ptr<EmbreeVisibility>> built = EmbreeVisibility::build(scene);
      if (!built) return built.error();
      own = std::move(built.value());
    }
    const EmbreeVisibility& tracer = occlusion.visibility ? *occlusion.visibility : *own;
    Progress progress("open area", mesh.size(), "elements", options.showProgress);
    occlusion.open = openFractions(mesh, tracer.embree(), tracer.margin(), options.seed,
                                   [&progress](std::size_t done) { progress.advance(done); });
    progress.finish();
    stats.set("mesh.buried_elements", std::int64_t(std::count(occlusion.open.begin(), occlusion.open.end(), 0.0)));
    stats.set("mesh.open_area_seconds", since(start));
  }
  return occlusion;
}

/// The share of the meshed area the system solves on, once the areas are restricted.
void recordOpenAreaFraction(const RadiosityResult& result, std::span<const double> open, Stats& stats) {
  if (open.empty()) return;
  double total = 0.0, openArea = 0.0;
  for (std::size_t i = 0; i < result.mesh.size(); ++i) {
    total += result.mesh.elements[i].area;
    openArea += result.system.area[i];
  }
  stats.set("mesh.open_area_fraction", total > 0.0 ? openArea / total : 1.0);
}

/// The solve's options with the caller's callback and then the status line
/// on every iteration; without a dense F (rows on demand) Southwell's
/// residual is a bound.
SolveOptions reportingTo(const RadiosityOptions& options, StatusLine& status, bool residualIsBound) {
  SolveOptions solve;
  solve.tolerance = options.settings.tolerance;
  solve.maxIterations = options.settings.maxIterations;
  solve.cancel = options.cancel;
  solve.start = options.start;
  solve.onState = options.onState;
  solve.onIteration = [&options, &status, tolerance = options.settings.tolerance,
                       residualIsBound](const IterationReport& report) {
    if (options.onIteration) options.onIteration(report);
    status.update(formatSolveStatus(report, tolerance, residualIsBound));
  };
  return solve;
}

/// F in full (on the CPU, or raycast on the GPU), checked, then solved with
/// the chosen solver; F is kept in the result when options.keepMatrix.
Result<Solution> solveDense(const Scene& scene, const RadiosityOptions& options, const FormFactorMethod& method,
                            const FormFactorOptions& ffOptions, const Occlusion& occlusion, RadiosityResult& result) {
  Stats& stats = result.stats;
  const std::size_t n = result.mesh.size();
  auto start = std::chrono::steady_clock::now();
  FormFactorCounters counters;
  FormFactorMatrix f;
  if (raycastOnGpu(options)) {
    GpuFormFactorFigures figures;
    Result<FormFactorMatrix> computed =
        computeRaycastFormFactorsOnGpu(scene, result.mesh, ffOptions, options.gpu, counters, &figures);
    if (!computed) return computed.error();
    f = std::move(computed.value());
    stats.set("form_factors.device", std::string("cuda"));
    stats.set("form_factors.gpu_trace_seconds", figures.traceSeconds);
    stats.set("form_factors.gpu_sample_seconds", figures.sampleSeconds);
    stats.set("bvh.build_seconds", figures.bvhBuildSeconds);
    stats.set("bvh.triangles", std::int64_t(figures.triangles));
  } else {
    Progress progress("form factors", n, "rows", options.showProgress);
    f = computeFormFactorMatrix(method, n, counters, [&progress](std::size_t rows) { progress.advance(rows); });
    progress.finish();
  }
  if (!occlusion.open.empty()) restrictToOpenArea(f, occlusion.open, result.system.area);
  recordOpenAreaFraction(result, occlusion.open, stats);
  recordCounters(stats, counters, since(start));
  const FormFactorChecks checks = checkFormFactors(f, result.system.area);
  recordChecks(stats, checks);
  if (options.settings.formFactors == FormFactorKind::Hemicube)
    recordHemicubeErrors(stats, options.settings, result.mesh, f, result.system.area);
  if (Status s = checkNoBadEntries(options.settings.formFactors, checks); !s) return s.error();
  result.checks = checks;
  stats.set("solver.storage", std::string("dense"));
  // Here rather than only in the solver, so the refusal can say where the element is.
  if (Status s = checkSolvable(result.system, f, &result.mesh); !s) return s.error();

  start = std::chrono::steady_clock::now();
  StatusLine status("solve", options.showProgress);
  const SolveOptions reporting = reportingTo(options, status, false);
  Result<Solution> solved = options.device == "cuda"
                                ? solveJacobiOnGpu(result.system, f, reporting, options.gpu, &stats)
                                : runSolver(options.settings.solver, result.system, f, reporting);
  status.finish();
  stats.set("solver.seconds", since(start));
  if (solved) {
    const EnergyBalance balance = energyBalance(result.system, f, solved->radiosity);
    const auto total = [](const DVec3& v) { return v.x + v.y + v.z; };
    stats.set("energy.emitted", total(balance.emitted));
    stats.set("energy.absorbed", total(balance.absorbed));
    stats.set("energy.escaped", total(balance.escaped));
  }
  if (options.keepMatrix) result.formFactors = std::move(f);
  return solved;
}

/// Southwell's progressive refinement with F's rows computed as it shoots
/// them, for meshes whose dense F would not fit.
Result<Solution> solveOnDemand(const RadiosityOptions& options, std::unique_ptr<FormFactorMethod> method,
                               const Occlusion& occlusion, RadiosityResult& result) {
  Stats& stats = result.stats;
  spdlog::info("dense F would not fit; progressive refinement computes rows on demand ({} elements)",
               result.mesh.size());
  stats.set("solver.storage", std::string("rows on demand"));
  const auto start = std::chrono::steady_clock::now();
  const std::vector<double>& open = occlusion.open;
  for (std::size_t i = 0; i < open.size(); ++i) result.system.area[i] *= open[i];
  recordOpenAreaFraction(result, open, stats);
  if (!open.empty()) method = restrictToOpenArea(std::move(method), open);
  OnDemandColumns columns(*method, result.system.area);
  StatusLine status("solve", options.showProgress);
  Result<Solution> solved = solveSouthwell(result.system, columns, reportingTo(options, status, true));
  status.finish();
  const double seconds = since(start);
  stats.set("solver.seconds", seconds);
  recordCounters(stats, columns.counters(), seconds);
  stats.set("form_factors.rows_computed", std::int64_t(columns.rowsComputed()));
  recordRowChecks(stats, columns.checks());
  if (Status s = checkNoBadEntries(options.settings.formFactors, columns.checks()); !s) return s.error();
  return solved;
}

void recordSolution(const RadiosityOptions& options, RadiosityResult& result);

/// Hierarchical radiosity (radiosity/hierarchical.h): the mesher's elements
/// without its limits are the roots, the limits bound how fine refinement
/// goes, and no F is formed, so no memory check applies.
Result<RadiosityResult> solveHierarchicalStep(const Scene& scene, const RadiosityOptions& options,
                                              Diagnostics& diagnostics) {
  RadiosityResult result;
  Stats& stats = result.stats;
  auto start = std::chrono::steady_clock::now();
  RadiosityOptions rootOptions = options;
  rootOptions.settings.maxElementArea = 0.0;
  rootOptions.settings.maxElementEdge = 0.0;
  const RadiosityMesh roots = options.mesh ? *options.mesh : meshForSolve(scene, rootOptions, diagnostics);
  const RadiositySystem rootSystem = makeSystem(roots, scene);
  stats.set("mesh.seconds", since(start));
  stats.set("mesh.patches", std::int64_t(roots.patches.size()));
  stats.set("hierarchical.root_elements", std::int64_t(roots.size()));
  if (roots.size() == 0)
    return Error{"the scene has no surfaces radiosity can mesh (quads, polygons or triangle meshes)"};

  start = std::chrono::steady_clock::now();
  Result<std::unique_ptr<EmbreeVisibility>> visibility = EmbreeVisibility::build(scene);
  if (!visibility) return visibility.error();
  stats.set("bvh.build_seconds", since(start));

  const RadiositySettings& settings = options.settings;
  StatusLine status("hierarchical", options.showProgress);
  HierarchicalOptions h;
  // The limits bound the leaves; only without either does a depth have to.
  const bool limited = settings.maxElementArea > 0.0 || settings.maxElementEdge > 0.0;
  h.floor = {settings.maxElementArea, settings.maxElementEdge, limited ? 24 : 6};
  h.visibility = visibility.value().get();
  h.seed = options.seed;
  h.solve = reportingTo(options, status, false);
  h.onStatus = [&status](const std::string& text) { status.update(text); };
  h.start = options.hierarchicalStart;
  h.onState = options.onHierarchicalState;
  if (options.restrictToOpenArea) {
    const EmbreeVisibility& tracer = *visibility.value();
    h.openFractions = [&tracer, seed = options.seed](const RadiosityMesh& mesh) {
      return openFractions(mesh, tracer.embree(), tracer.margin(), seed);
    };
  }
  h.closedFractions = [&tracer = *visibility.value(), seed = options.seed](const RadiosityMesh& mesh) {
    return closedFractions(mesh, tracer.embree(), tracer.margin(), seed);
  };
  start = std::chrono::steady_clock::now();
  Result<HierarchicalSolution> solved = solveHierarchical(roots, rootSystem, h);
  status.finish();
  if (!solved) return solved.error();
  HierarchicalSolution& s = solved.value();
  for (const std::string& warning : s.warnings) diagnostics.warn("hierarchical_links", warning);
  stats.set("solver.seconds", since(start));
  stats.set("solver.name", std::string(settingName(settings.solver)));
  stats.set("solver.storage", std::string("hierarchical"));
  stats.set("mesh.elements", std::int64_t(s.mesh.size()));
  stats.set("mesh.vertices", std::int64_t(s.mesh.vertices.size()));
  stats.set("hierarchical.epsilon", h.epsilon);
  stats.set("hierarchical.links", std::int64_t(s.links));
  stats.set("hierarchical.cluster_links", std::int64_t(s.clusterLinks));
  stats.set("hierarchical.nodes", std::int64_t(s.nodes));
  stats.set("hierarchical.passes", std::int64_t(s.passes));
  stats.set("hierarchical.refine_seconds", s.refineSeconds);
  stats.set("hierarchical.link_seconds", s.linkSeconds);
  stats.set("hierarchical.iterate_seconds", s.solveSeconds);
  stats.set("hierarchical.bytes", double(s.bytes));
  stats.set("form_factors.rays", std::int64_t(s.rays));
  if (!s.openFraction.empty())
    stats.set("mesh.buried_elements",
              std::int64_t(std::count(s.openFraction.begin(), s.openFraction.end(), 0.0)));
  DVec3 emitted(0.0), absorbed(0.0), leaving(0.0), arriving(0.0);
  for (std::size_t i = 0; i < s.mesh.size(); ++i) {
    const double a = s.system.area[i];
    emitted += a * s.system.emission[i];
    absorbed += a * (DVec3(1.0) - s.system.reflectance[i]) * s.irradiance[i];
    leaving += a * s.solution.radiosity[i];
    arriving += a * s.irradiance[i];
  }
  const auto total = [](const DVec3& v) { return v.x + v.y + v.z; };
  stats.set("energy.emitted", total(emitted));
  stats.set("energy.absorbed", total(absorbed));
  stats.set("energy.escaped", total(leaving - arriving));
  result.mesh = std::move(s.mesh);
  result.system = std::move(s.system);
  result.solution = std::move(s.solution);
  result.hierarchicalState = std::move(s.state);
  result.indirectIrradiance = std::move(s.indirectIrradiance);
  recordSolution(options, result);
  stats.set("device", options.device);
  return result;
}

/// The solver.* figures of the solution, with this machine's read bandwidth
/// beside Jacobi's when asked.
void recordSolution(const RadiosityOptions& options, RadiosityResult& result) {
  Stats& stats = result.stats;
  const Solution& s = result.solution;
  stats.set("solver.iterations", std::int64_t(s.iterations));
  stats.set("solver.residual", s.residual);
  stats.set("solver.residual_is_bound", std::int64_t(s.residualIsBound));
  stats.set("solver.converged", std::int64_t(s.converged));
  stats.set("solver.tolerance", options.settings.tolerance);
  if (s.iterations == 0) return;
  // Jacobi makes iterations + 1 products; each reads F once.
  const double perIteration = stats.number("solver.seconds") / (s.iterations + 1);
  stats.set("solver.seconds_per_iteration", perIteration);
  if (options.measureBandwidth && options.settings.solver == SolverKind::Jacobi && result.checks &&
      options.device == "cpu") {
    const double matrixBytes = FormFactorMatrix::bytesFor(result.mesh.size());
    const double bandwidth = measureReadBandwidth(std::size_t(std::max(matrixBytes, 256.0 * 1024 * 1024)));
    stats.set("memory.read_bytes_per_second", bandwidth);
    stats.set("solver.matrix_bytes_per_second", matrixBytes / perIteration);
    if (bandwidth > 0.0) stats.set("solver.bandwidth_fraction", matrixBytes / perIteration / bandwidth);
  }
}

}  // namespace

Result<RadiosityResult> solveRadiosity(const Scene& scene, const RadiosityOptions& options, Diagnostics& diagnostics) {
  if (Status s = checkOptions(options); !s) return s.error();
  if (options.settings.solver == SolverKind::Hierarchical) return solveHierarchicalStep(scene, options, diagnostics);
  if (options.settings.adaptiveThreshold > 0.0 && !options.mesh)
    return solveRadiosityAdaptive(scene, options, diagnostics);

  RadiosityResult result;
  Stats& stats = result.stats;
  if (Status s = meshScene(scene, options, diagnostics, result); !s) return s.error();
  // Before the form factors, which take the time: the identity of a checkpoint
  // pins the scene file, not the meshes and files it includes.
  if (options.start && options.start->radiosity.size() != result.mesh.size())
    return Error{fmt::format("the solve to continue has {} elements, but the scene meshes into {}: a file it "
                             "includes has changed since the checkpoint; solve again without --resume",
                             options.start->radiosity.size(), result.mesh.size())};
  // Before the open-area strata and the BVH: a dense F that cannot fit is
  // known from n alone, and on a large mesh those take a minute.
  const Result<Storage> storage = chooseStorage(result.mesh.size(), options);
  if (!storage) return storage.error();
  Result<Occlusion> occlusion = prepareOcclusion(scene, options, result.mesh, stats);
  if (!occlusion) return occlusion.error();

  const RadiositySettings& settings = options.settings;
  const FormFactorOptions ffOptions = FormFactorOptions::from(settings, options.seed, occlusion->visibility.get());
  Result<std::unique_ptr<FormFactorMethod>> method = makeFormFactorMethod(settings.formFactors, result.mesh, ffOptions);
  if (!method) return method.error();
  stats.set("form_factors.method", std::string(settingName(settings.formFactors)));
  stats.set("form_factors.dense_bytes", FormFactorMatrix::bytesFor(result.mesh.size()));
  stats.set("solver.name", std::string(settingName(settings.solver)));

  Result<Solution> solved =
      storage.value() == Storage::Dense
          ? solveDense(scene, options, *method.value(), ffOptions, occlusion.value(), result)
          : solveOnDemand(options, std::move(method.value()), occlusion.value(), result);
  if (!solved) return solved.error();
  result.solution = std::move(solved.value());
  recordSolution(options, result);
  stats.set("device", options.device);
  return result;
}

RadiosityMesh meshForSolve(const Scene& scene, const RadiosityOptions& options, Diagnostics& diagnostics) {
  const std::size_t solids = scene.shapes.size() + scene.csgs.size();
  // Polygons and meshes take milliseconds; only solids are tessellated.
  Progress progress("mesh", solids, "solids", options.showProgress && solids > 0);
  RadiosityMesh mesh = buildRadiosityMesh(scene, MeshingLimits::from(options.settings), diagnostics,
                                          [&progress](std::size_t done) { progress.advance(done); });
  progress.finish();
  const RadiositySettings& s = options.settings;
  if (s.formFactors == FormFactorKind::Hemicube && s.hemicubeSubdivide > 0.0) {
    const HemicubeSubdivision sub = subdivideForHemicube(mesh, s.hemicubeSubdivide, std::size_t(s.maxElements));
    if (sub.budgetHit)
      diagnostics.warn("hemicube_subdivide",
                       fmt::format("radiosity.hemicube_subdivide {:g} stopped at radiosity.max_elements {} with "
                                   "elements still {:.3g} times wider than the distance to their nearest patches; "
                                   "raise max_elements or the threshold",
                                   s.hemicubeSubdivide, s.maxElements, sub.largest));
  }
  return mesh;
}

EnergyBalance energyBalance(const RadiositySystem& system, const FormFactorMatrix& f, std::span<const DVec3> b) {
  EnergyBalance e;
  const std::size_t n = system.size();
  std::vector<DVec3> arriving(n, DVec3(0.0));
  for (std::size_t i = 0; i < n; ++i) {
    const DVec3 leaving = system.area[i] * b[i];
    double rowSum = 0.0;
    const std::span<const float> row = f.row(i);
    for (std::size_t j = 0; j < n; ++j) {
      if (row[j] == 0.0f) continue;
      rowSum += row[j];
      arriving[j] += double(row[j]) * leaving;
    }
    e.escaped += (1.0 - rowSum) * leaving;
    e.emitted += system.area[i] * system.emission[i];
  }
  for (std::size_t j = 0; j < n; ++j) e.absorbed += (DVec3(1.0) - system.reflectance[j]) * arriving[j];
  return e;
}

std::string patchesCsv(const RadiosityMesh& mesh, const RadiositySystem& system, std::span<const DVec3> b) {
  std::string out = "id,area,cx,cy,cz,nx,ny,nz,rho_r,rho_g,rho_b,e_r,e_g,e_b,b_r,b_g,b_b,patch\n";
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const Element& e = mesh.elements[i];
    const DVec3& rho = system.reflectance[i];
    const DVec3& em = system.emission[i];
    out += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
                       "{:.9g},{:.9g},{:.9g},{}\n",
                       i, e.area, e.centroid.x, e.centroid.y, e.centroid.z, e.normal.x, e.normal.y, e.normal.z, rho.x,
                       rho.y, rho.z, em.x, em.y, em.z, b[i].x, b[i].y, b[i].z, e.patch);
  }
  return out;
}

std::string matrixCsv(const FormFactorMatrix& f) {
  std::string out = "i,j,f\n";
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::span<const float> row = f.row(i);
    for (std::size_t j = 0; j < row.size(); ++j)
      if (row[j] != 0.0f) out += fmt::format("{},{},{:.9g}\n", i, j, row[j]);
  }
  return out;
}

std::string reportCsv(const Solution& solution) {
  std::string out = "iteration,residual,unshot,seconds\n";
  for (const IterationReport& r : solution.reports) {
    const std::string unshot = std::isnan(r.unshot) ? std::string() : fmt::format("{:.9g}", r.unshot);
    out += fmt::format("{},{:.9g},{},{:.6f}\n", r.iteration, r.residual, unshot, r.seconds);
  }
  return out;
}

}  // namespace penumbra
