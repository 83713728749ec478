#include "radiosity/solver.h"

#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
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

namespace {

/// One row's sums as the scalar definition makes them: even j into s, odd j
/// into t, s + t at the end (two independent add chains per channel).
DVec3 gatherRow(const float* row, const double* b0, const double* b1, const double* b2, std::size_t n) {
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
  return DVec3(s0 + t0, s1 + t1, s2 + t2);
}

#if defined(__SSE2__)
/// Two rows at once, each with exactly gatherRow's operations and order
/// (lane 0 of a sum is gatherRow's s, lane 1 its t; no FMA, so the same
/// roundings): the two rows share every load of B, which otherwise moves six
/// bytes of B through the cache per byte of F and, not F, bounds the loop.
void gatherRowPair(const float* rowA, const float* rowB, const double* b0, const double* b1, const double* b2,
                   std::size_t n, DVec3& outA, DVec3& outB) {
  __m128d a0 = _mm_setzero_pd(), a1 = a0, a2 = a0, c0 = a0, c1 = a0, c2 = a0;
  std::size_t j = 0;
  for (; j + 1 < n; j += 2) {
    const __m128d fa = _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(rowA + j))));
    const __m128d fb = _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(rowB + j))));
    const __m128d v0 = _mm_loadu_pd(b0 + j), v1 = _mm_loadu_pd(b1 + j), v2 = _mm_loadu_pd(b2 + j);
    a0 = _mm_add_pd(a0, _mm_mul_pd(fa, v0));
    a1 = _mm_add_pd(a1, _mm_mul_pd(fa, v1));
    a2 = _mm_add_pd(a2, _mm_mul_pd(fa, v2));
    c0 = _mm_add_pd(c0, _mm_mul_pd(fb, v0));
    c1 = _mm_add_pd(c1, _mm_mul_pd(fb, v1));
    c2 = _mm_add_pd(c2, _mm_mul_pd(fb, v2));
  }
  alignas(16) double a[6], c[6];
  _mm_store_pd(a, a0), _mm_store_pd(a + 2, a1), _mm_store_pd(a + 4, a2);
  _mm_store_pd(c, c0), _mm_store_pd(c + 2, c1), _mm_store_pd(c + 4, c2);
  if (j < n) {
    const double fa = rowA[j], fb = rowB[j];
    a[0] += fa * b0[j], a[2] += fa * b1[j], a[4] += fa * b2[j];
    c[0] += fb * b0[j], c[2] += fb * b1[j], c[4] += fb * b2[j];
  }
  outA = DVec3(a[0] + a[1], a[2] + a[3], a[4] + a[5]);
  outB = DVec3(c[0] + c[1], c[2] + c[3], c[4] + c[5]);
}
#endif

}  // namespace

void gather(const FormFactorMatrix& f, const ChannelVectors& b, std::vector<DVec3>& out) {
  const std::size_t n = f.size();
  out.resize(n);
  const double* b0 = b.c[0].data();
  const double* b1 = b.c[1].data();
  const double* b2 = b.c[2].data();
  // Blocks of rows, each written by one task (64 rows of DVec3 are 1.5 KiB, so
  // neighbouring tasks share no cache line but at the block ends). The order
  // of every sum is fixed: results do not depend on the thread count.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& rows) {
    std::size_t i = rows.begin();
#if defined(__SSE2__)
    for (; i + 1 < rows.end(); i += 2)
      gatherRowPair(f.row(i).data(), f.row(i + 1).data(), b0, b1, b2, n, out[i], out[i + 1]);
#endif
    for (; i < rows.end(); ++i) out[i] = gatherRow(f.row(i).data(), b0, b1, b2, n);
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
