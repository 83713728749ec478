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

void recordChecks(Stats& stats, const FormFactorChecks& c) {
  stats.set("form_factors.reciprocity_error", c.reciprocityError);
  stats.set("form_factors.min_row_sum", c.minRowSum);
  stats.set("form_factors.max_row_sum", c.maxRowSum);
  stats.set("form_factors.rows_above_one", std::int64_t(c.rowsAboveOne));
  stats.set("form_factors.negative", std::int64_t(c.negative));
  stats.set("form_factors.not_finite", std::int64_t(c.notFinite));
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

}  // namespace

Result<RadiosityResult> solveRadiosity(const Scene& scene, const RadiosityOptions& options, Diagnostics& diagnostics) {
  const RadiositySettings& settings = options.settings;
  if (Status s = validateSettings(settings); !s) return s.error();
  if (options.device != "cpu" && options.device != "cuda")
    return Error{"unknown device '" + options.device + "'; use cpu or cuda"};
  if (options.device == "cuda")
    if (Status s = checkGpuSolve(settings.solver, options.gpu); !s) return s.error();
  const bool gpuFormFactors = options.device == "cuda" && settings.formFactors == FormFactorKind::Raycast;

  if (settings.adaptiveThreshold > 0.0 && !options.mesh) return solveRadiosityAdaptive(scene, options, diagnostics);

  RadiosityResult result;
  Stats& stats = result.stats;
  auto start = std::chrono::steady_clock::now();
  result.mesh = options.mesh ? *options.mesh : meshForSolve(scene, options, diagnostics);
  result.system = makeSystem(result.mesh, scene);
  const std::size_t n = result.mesh.size();
  stats.set("mesh.seconds", since(start));
  stats.set("mesh.patches", std::int64_t(result.mesh.patches.size()));
  stats.set("mesh.elements", std::int64_t(n));
  stats.set("mesh.vertices", std::int64_t(result.mesh.vertices.size()));
  if (n == 0) return Error{"the scene has no surfaces radiosity can mesh (quads, polygons or triangle meshes)"};
  // Before the open-area strata and the BVH: a dense F that cannot fit is
  // known from n alone, and on a large mesh those take a minute.
  const double available = options.availableBytes ? *options.availableBytes : availableMemoryBytes().value_or(0.0);
  const Status fits = checkDenseFormFactorsFit(n, available);
  if (!fits.ok() && (settings.solver != SolverKind::Southwell || options.keepMatrix)) {
    const std::string why = options.keepMatrix ? " (--matrix needs the dense matrix)" : "";
    return Error{fits.message() + why};
  }

  std::unique_ptr<EmbreeVisibility> visibility;
  if (settings.formFactors != FormFactorKind::Hemicube && !gpuFormFactors) {  // analytic and raycast trace visibility
    start = std::chrono::steady_clock::now();
    Result<std::unique_ptr<EmbreeVisibility>> built = EmbreeVisibility::build(scene);
    if (!built) return built.error();
    visibility = std::move(built.value());
    stats.set("bvh.build_seconds", since(start));
  }
  // Elements partly inside solids solve for their open part (radiosity/open_area.h); the hemicube's
  // centroid rows are point estimates that a buried share does not dilute.
  std::vector<double> open;
  if (options.restrictToOpenArea && settings.formFactors != FormFactorKind::Hemicube) {
    start = std::chrono::steady_clock::now();
    std::unique_ptr<EmbreeVisibility> own;
    if (!visibility) {
      Result<std::unique_ptr<EmbreeVisibility>> built = EmbreeVisibility::build(scene);
      if (!built) return built.error();
      own = std::move(built.value());
    }
    const EmbreeVisibility& tracer = visibility ? *visibility : *own;
    Progress progress("open area", n, "elements", options.showProgress);
    open = openFractions(result.mesh, tracer.embree(), tracer.margin(), options.seed,
                         [&progress](std::size_t done) { progress.advance(done); });
    progress.finish();
    stats.set("mesh.buried_elements", std::int64_t(std::count(open.begin(), open.end(), 0.0)));
    stats.set("mesh.open_area_seconds", since(start));
  }
  // The share of the meshed area the system solves on, once the areas are restricted.
  const auto recordOpenArea = [&] {
    if (open.empty()) return;
    double total = 0.0, openArea = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      total += result.mesh.elements[i].area;
      openArea += result.system.area[i];
    }
    stats.set("mesh.open_area_fraction", total > 0.0 ? openArea / total : 1.0);
  };
  const FormFactorOptions ffOptions = FormFactorOptions::from(settings, options.seed, visibility.get());
  Result<std::unique_ptr<FormFactorMethod>> made = makeFormFactorMethod(settings.formFactors, result.mesh, ffOptions);
  if (!made) return made.error();
  std::unique_ptr<FormFactorMethod> method = std::move(made.value());
  stats.set("form_factors.method", std::string(settingName(settings.formFactors)));

  stats.set("form_factors.dense_bytes", FormFactorMatrix::bytesFor(n));
  SolveOptions solve;
  solve.tolerance = settings.tolerance;
  solve.maxIterations = settings.maxIterations;
  solve.cancel = options.cancel;
  // The caller's callback, then the status line; without a dense F (rows on
  // demand) Southwell's residual is a bound.
  const auto reportingTo = [&](StatusLine& status, bool residualIsBound) {
    SolveOptions withStatus = solve;
    withStatus.onIteration = [&options, &status, tolerance = settings.tolerance,
                              residualIsBound](const IterationReport& report) {
      if (options.onIteration) options.onIteration(report);
      status.update(formatSolveStatus(report, tolerance, residualIsBound));
    };
    return withStatus;
  };
  stats.set("solver.name", std::string(settingName(settings.solver)));

  Result<Solution> solved = Error{""};
  if (fits.ok()) {
    start = std::chrono::steady_clock::now();
    FormFactorCounters counters;
    FormFactorMatrix f;
    if (gpuFormFactors) {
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
      f = computeFormFactorMatrix(*method, n, counters, [&progress](std::size_t rows) { progress.advance(rows); });
      progress.finish();
    }
    if (!open.empty()) restrictToOpenArea(f, open, result.system.area);
    recordOpenArea();
    recordCounters(stats, counters, since(start));
    const FormFactorChecks checks = checkFormFactors(f, result.system.area);
    recordChecks(stats, checks);
    if (checks.negative + checks.notFinite > 0)
      return Error{fmt::format("the {} form factors hold {} negative and {} NaN or infinite entries; this is a bug",
                               settingName(settings.formFactors), checks.negative, checks.notFinite)};
    result.checks = checks;
    stats.set("solver.storage", std::string("dense"));
    start = std::chrono::steady_clock::now();
    StatusLine status("solve", options.showProgress);
    const SolveOptions reporting = reportingTo(status, false);
    solved = options.device == "cuda" ? solveJacobiOnGpu(result.system, f, reporting, options.gpu, &stats)
                                      : runSolver(settings.solver, result.system, f, reporting);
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
  } else {
    spdlog::info("dense F would not fit; progressive refinement computes rows on demand ({} elements)", n);
    stats.set("solver.storage", std::string("rows on demand"));
    start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < open.size(); ++i) result.system.area[i] *= open[i];
    recordOpenArea();
    if (!open.empty()) method = restrictToOpenArea(std::move(method), open);
    OnDemandColumns columns(*method, result.system.area);
    StatusLine status("solve", options.showProgress);
    solved = solveSouthwell(result.system, columns, reportingTo(status, true));
    status.finish();
    const double seconds = since(start);
    stats.set("solver.seconds", seconds);
    recordCounters(stats, columns.counters(), seconds);
    stats.set("form_factors.rows_computed", std::int64_t(columns.rowsComputed()));
    const FormFactorChecks& checks = columns.checks();
    stats.set("form_factors.min_row_sum", checks.minRowSum);
    stats.set("form_factors.max_row_sum", checks.maxRowSum);
    stats.set("form_factors.rows_above_one", std::int64_t(checks.rowsAboveOne));
    stats.set("form_factors.negative", std::int64_t(checks.negative));
    stats.set("form_factors.not_finite", std::int64_t(checks.notFinite));
    if (checks.negative + checks.notFinite > 0)
      return Error{fmt::format("the {} form factors hold {} negative and {} NaN or infinite entries; this is a bug",
                               settingName(settings.formFactors), checks.negative, checks.notFinite)};
  }
  if (!solved) return solved.error();
  result.solution = std::move(solved.value());
  const Solution& s = result.solution;
  stats.set("solver.iterations", std::int64_t(s.iterations));
  stats.set("solver.residual", s.residual);
  stats.set("solver.residual_is_bound", std::int64_t(s.residualIsBound));
  stats.set("solver.converged", std::int64_t(s.converged));
  stats.set("solver.tolerance", settings.tolerance);
  if (s.iterations > 0) {
    // Jacobi makes iterations + 1 products; each reads F once.
    const double perIteration = stats.number("solver.seconds") / (s.iterations + 1);
    stats.set("solver.seconds_per_iteration", perIteration);
    if (options.measureBandwidth && settings.solver == SolverKind::Jacobi && result.checks && options.device == "cpu") {
      const double matrixBytes = FormFactorMatrix::bytesFor(n);
      const double bandwidth = measureReadBandwidth(std::size_t(std::max(matrixBytes, 256.0 * 1024 * 1024)));
      stats.set("memory.read_bytes_per_second", bandwidth);
      stats.set("solver.matrix_bytes_per_second", matrixBytes / perIteration);
      if (bandwidth > 0.0) stats.set("solver.bandwidth_fraction", matrixBytes / perIteration / bandwidth);
    }
  }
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
