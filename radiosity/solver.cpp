#include "radiosity/solver.h"

#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "radiosity/solver_common.h"

namespace penumbra {
namespace detail {

void ChannelVectors::assign(std::span<const DVec3> v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) c[k][i] = v[i][k];
}

void gather(const FormFactorMatrix& f, const ChannelVectors& b, std::vector<DVec3>& out, GatherPath path) {
  const std::size_t n = f.size();
  out.resize(n);
  const GatherInput in{n == 0 ? nullptr : f.row(0).data(), n, {b.c[0].data(), b.c[1].data(), b.c[2].data()}};
  // Blocks of rows, each written by one task (64 rows of DVec3 are 1.5 KiB, so
  // neighbouring tasks share no cache line but at the block ends). Every
  // kernel sums every row in the same order (gather_kernels.h): results
  // depend neither on the thread count nor on the kernel.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& rows) {
    gatherRows(path, in, rows.begin(), rows.end(), out.data() + rows.begin());
  });
}

void gather(const FormFactorMatrix& f, const ChannelVectors& b, std::vector<DVec3>& out) {
  gather(f, b, out, fastestGatherPath());
}

double norm(std::span<const DVec3> v) {
  double sum = 0.0;
  for (const DVec3& x : v) sum += glm::dot(x, x);
  return std::sqrt(sum);
}

double residualNorm(const RadiositySystem& s, std::span<const DVec3> gathered, std::span<const DVec3> b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const DVec3 r = s.emission[i] + s.reflectance[i] * gathered[i] - b[i];
    sum += glm::dot(r, r);
  }
  return std::sqrt(sum);
}

void record(Solution& solution, const SolveOptions& options, const IterationReport& report) {
  solution.reports.push_back(report);
  if (options.onIteration) options.onIteration(report);
}

void finish(Solution& solution, const SolveOptions& options, const std::string& solver) {
  solution.converged = solution.residual < options.tolerance;
  if (solution.converged) return;
  if (solution.cancelled) {
    solution.warning = fmt::format("{} was interrupted after {} iterations, at relative residual {:.3g}{}", solver,
                                   solution.iterations, solution.residual, solution.residualIsBound ? " (bound)" : "");
    spdlog::warn("{}", solution.warning);
    return;
  }
  solution.warning = fmt::format(
      "{} stopped at the iteration limit ({}) with relative residual {:.3g}{} above the tolerance {:.3g}; raise "
      "--max-iterations or loosen --tolerance",
      solver, options.maxIterations, solution.residual, solution.residualIsBound ? " (bound)" : "",
      options.tolerance);
  spdlog::warn("{}", solution.warning);
}

Result<int> beginAt(const RadiositySystem& system, const SolveOptions& options, Solution& solution,
                    std::vector<DVec3>& b, std::vector<DVec3>* unshot) {
  const std::size_t n = system.size();
  const SolveStart* start = options.start;
  if (!start) {
    b = system.emission;
    if (unshot) *unshot = system.emission;
    return 0;
  }
  if (start->radiosity.size() != n)
    return Error{fmt::format("the iterate to continue from has {} elements; this system has {}",
                             start->radiosity.size(), n)};
  if (unshot && start->unshot.size() != n)
    return Error{fmt::format("progressive refinement continues from B and the unshot radiosity; the iterate to "
                             "continue from has {} unshot values for {} elements",
                             start->unshot.size(), n)};
  if (start->iteration < 0) return Error{"the iterate to continue from has a negative iteration number"};
  b = start->radiosity;
  if (unshot) *unshot = start->unshot;
  solution.reports = start->reports;
  return start->iteration;
}

void reportState(const SolveOptions& options, const SolveClock& clock, int iteration, std::span<const DVec3> b,
                 std::span<const DVec3> unshot, const Solution& solution) {
  if (!options.onState) return;
  // The rows before this iterate's: continuing measures its residual again.
  std::span<const IterationReport> earlier(solution.reports);
  while (!earlier.empty() && earlier.back().iteration >= iteration) earlier = earlier.first(earlier.size() - 1);
  options.onState({iteration, clock.seconds(), b, unshot, earlier});
}

std::optional<Result<Solution>> refusedOrTrivial(const RadiositySystem& system, const FormFactorMatrix* dense,
                                                 const SolveOptions& options) {
  if (dense)
    if (Status s = checkSolvable(system, *dense); !s) return Result<Solution>(s.error());
  if (norm(system.emission) > 0.0) return std::nullopt;
  Solution solution;
  solution.radiosity.assign(system.size(), DVec3(0.0));
  solution.residual = 0.0;
  solution.converged = true;
  record(solution, options, {0, 0.0, std::numeric_limits<double>::quiet_NaN(), 0.0});
  return Result<Solution>(std::move(solution));
}

}  // namespace detail

void DenseColumns::column(std::size_t i, std::span<double> out) {
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = f_(j, i);
}

void OnDemandColumns::column(std::size_t i, std::span<double> out) {
  method_.computeRow(i, row_, counters_);
  double rowSum = 0.0;
  for (float fij : row_) {
    if (!std::isfinite(fij)) {
      ++checks_.notFinite;
      continue;
    }
    if (fij < 0.0f) ++checks_.negative;
    if (fij != 0.0f) ++checks_.nonzero;
    rowSum += fij;
  }
  checks_.minRowSum = rowsComputed_ == 0 ? rowSum : std::min(checks_.minRowSum, rowSum);
  checks_.maxRowSum = rowsComputed_ == 0 ? rowSum : std::max(checks_.maxRowSum, rowSum);
  if (rowSum > 1.0 + FormFactorChecks::kRowSumSlack) ++checks_.rowsAboveOne;
  ++rowsComputed_;
  // An element wholly buried (radiosity/open_area.h) has no area to receive on.
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = area_[j] > 0.0 ? area_[i] * double(row_[j]) / area_[j] : 0.0;
}

Status checkSolvable(const RadiositySystem& system, const FormFactorMatrix& f, const RadiosityMesh* mesh) {
  const std::size_t n = system.size();
  if (n == 0) return {};
  // Each row summed in order of j, as one add chain; eight rows at a time, so
  // that eight independent chains hide the adds' latency (one chain alone made
  // this check, which reads all of F, cost as much as a Jacobi iteration).
  std::vector<double> rowSum(n, 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& rows) {
    constexpr std::size_t kRows = 8;
    std::size_t i = rows.begin();
    for (; i + kRows <= rows.end(); i += kRows) {
      double sum[kRows] = {};
      const float* row[kRows];
      for (std::size_t r = 0; r < kRows; ++r) row[r] = f.row(i + r).data();
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t r = 0; r < kRows; ++r) sum[r] += row[r][j];
      for (std::size_t r = 0; r < kRows; ++r) rowSum[i + r] = sum[r];
    }
    for (; i < rows.end(); ++i)
      for (float fij : f.row(i)) rowSum[i] += fij;
  });
  // The element and channel that reflect the largest multiple of what they receive.
  std::size_t worst = 0;
  int channel = 0;
  double most = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      if (system.reflectance[i][c] * rowSum[i] > most) {
        most = system.reflectance[i][c] * rowSum[i];
        worst = i;
        channel = c;
      }
  if (1.0 - most > 1e-6) return {};
  const double rho = system.reflectance[worst][channel];
  const double sum = rowSum[worst];
  const char* channelName = channel == 0 ? "red" : channel == 1 ? "green" : "blue";
  std::string where = fmt::format("element {}", worst);
  if (mesh && worst < mesh->size()) {
    const Element& e = mesh->elements[worst];
    where += fmt::format(" (patch {}, centroid {:.6g} {:.6g} {:.6g})", e.patch, e.centroid.x, e.centroid.y,
                         e.centroid.z);
  }
  if (sum > 1.0 + FormFactorChecks::kRowSumSlack)
    return Error{fmt::format(
        "no steady state exists: in the {} channel {} has form factors summing to {:.6g}, more than the 1 a closed "
        "scene allows, and with its reflectance {:.6g} it reflects {:.6g} times the light it receives, so radiosity "
        "grows without bound. The excess is the form-factor method's error on this mesh: use a finer mesh "
        "(radiosity.max_element_edge), more samples (radiosity.raycast_samples, radiosity.hemicube_resolution) or "
        "--form-factors analytic",
        channelName, where, sum, rho, most)};
  return Error{fmt::format(
      "no steady state exists: in the {} channel {} reflects {:.6g} times the light it receives (reflectance {:.6g}, "
      "form-factor row sum {:.6g}: the scene is closed around it), so radiosity grows without bound; lower the "
      "reflectance below {:.6g} (0.999 still solves) or open the scene",
      channelName, where, most, rho, sum, rho)};
}


double relativeResidual(const RadiositySystem& system, const FormFactorMatrix& f, std::span<const DVec3> b) {
  detail::ChannelVectors channels(b.size());
  channels.assign(b);
  std::vector<DVec3> gathered;
  detail::gather(f, channels, gathered);
  const double r = detail::residualNorm(system, gathered, b);
  const double size = detail::norm(b);
  if (size == 0.0) return r == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return r / size;
}

SolveStateView stateOf(const Solution& solution) {
  std::span<const IterationReport> earlier(solution.reports);
  const double seconds = earlier.empty() ? 0.0 : earlier.back().seconds;
  while (!earlier.empty() && earlier.back().iteration >= solution.iterations)
    earlier = earlier.first(earlier.size() - 1);
  return {solution.iterations, seconds, solution.radiosity, solution.unshot, earlier};
}

std::vector<DVec3> displayRadiosity(const RadiositySystem& system, const Solution& solution) {
  std::vector<DVec3> out(solution.radiosity);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] += system.reflectance[i] * solution.ambient;
  return out;
}

}  // namespace penumbra
