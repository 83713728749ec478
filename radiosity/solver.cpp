#include "radiosity/solver.h"

#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "radiosity/solver_common.h"

namespace penumbra {
namespace detail {

void ChannelVectors::assign(std::span<const DVec3> v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) c[k][i] = v[i][k];
}

void gather(const FormFactorMatrix& f, const ChannelVectors& b, std::vector<DVec3>& out) {
  const std::size_t n = f.size();
  out.resize(n);
  const double* b0 = b.c[0].data();
  const double* b1 = b.c[1].data();
  const double* b2 = b.c[2].data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& rows) {
    for (std::size_t i = rows.begin(); i != rows.end(); ++i) {
      const float* row = f.row(i).data();
      // Two interleaved sums per channel: independent add chains, so the
      // loop is bound by reading F rather than by the adds' latency (the
      // order is fixed, so results do not depend on the thread count).
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, t0 = 0.0, t1 = 0.0, t2 = 0.0;
      std::size_t j = 0;
      for (; j + 1 < n; j += 2) {
        const double f0 = row[j], f1 = row[j + 1];
        s0 += f0 * b0[j];
        s1 += f0 * b1[j];
        s2 += f0 * b2[j];
        t0 += f1 * b0[j + 1];
        t1 += f1 * b1[j + 1];
        t2 += f1 * b2[j + 1];
      }
      if (j < n) {
        const double fij = row[j];
        s0 += fij * b0[j];
        s1 += fij * b1[j];
        s2 += fij * b2[j];
      }
      out[i] = DVec3(s0 + t0, s1 + t1, s2 + t2);
    }
  });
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
  solution.warning = fmt::format(
      "{} stopped at the iteration limit ({}) with relative residual {:.3g}{} above the tolerance {:.3g}; raise "
      "--max-iterations or loosen --tolerance",
      solver, options.maxIterations, solution.residual, solution.residualIsBound ? " (bound)" : "",
      options.tolerance);
  spdlog::warn("{}", solution.warning);
}

bool solvedTrivially(const RadiositySystem& system, const SolveOptions& options, Solution& solution) {
  if (norm(system.emission) > 0.0) return false;
  solution.radiosity.assign(system.size(), DVec3(0.0));
  solution.residual = 0.0;
  solution.converged = true;
  record(solution, options, {0, 0.0, std::numeric_limits<double>::quiet_NaN(), 0.0});
  return true;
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
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = area_[i] * double(row_[j]) / area_[j];
}

Status checkSolvable(const RadiositySystem& system, const FormFactorMatrix& f) {
  const std::size_t n = system.size();
  if (n == 0) return {};
  DVec3 leastLoss(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    double rowSum = 0.0;
    for (float fij : f.row(i)) rowSum += fij;
    leastLoss = glm::min(leastLoss, DVec3(1.0) - system.reflectance[i] * rowSum);
  }
  for (int c = 0; c < 3; ++c)
    if (leastLoss[c] <= 1e-6)
      return Error{fmt::format(
          "no steady state exists: in the {} channel every element reflects all the light it receives and the "
          "scene is closed (reflectance 1 with form-factor rows summing to 1), so radiosity grows without bound; "
          "lower the reflectance below 1 (0.999 still solves) or open the scene",
          c == 0 ? "red" : c == 1 ? "green" : "blue")};
  return {};
}

std::vector<std::string> solverNames() { return {"jacobi", "gauss-seidel", "southwell"}; }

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

std::vector<DVec3> displayRadiosity(const RadiositySystem& system, const Solution& solution) {
  std::vector<DVec3> out(solution.radiosity);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] += system.reflectance[i] * solution.ambient;
  return out;
}

}  // namespace penumbra
