// Gauss-Seidel: the Jacobi update done in place, row by row, so each row sees
// the rows above it already updated. Sequential by nature; the residual is
// measured with a separate (parallel) product after each sweep.
#include <limits>

#include "radiosity/solver.h"
#include "radiosity/solver_common.h"

namespace penumbra {

Result<Solution> solveGaussSeidel(const RadiositySystem& system, const FormFactorMatrix& f,
                                  const SolveOptions& options) {
  if (auto early = detail::refusedOrTrivial(system, &f, options)) return std::move(*early);
  Solution solution;
  const std::size_t n = system.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  detail::SolveClock clock(options);
  std::vector<DVec3> current, gathered;
  const Result<int> first = detail::beginAt(system, options, solution, current);
  if (!first) return first.error();
  detail::ChannelVectors b(n);
  b.assign(current);
  for (int k = first.value();; ++k) {
    detail::gather(f, b, gathered);
    solution.residual = detail::residualNorm(system, gathered, current) / detail::norm(current);
    solution.iterations = k;
    detail::record(solution, options, {k, solution.residual, nan, clock.seconds()});
    if (solution.residual < options.tolerance || k >= options.maxIterations || detail::stopRequested(options, solution))
      break;
    for (std::size_t i = 0; i < n; ++i) {
      const float* row = f.row(i).data();
      double s0 = 0.0, s1 = 0.0, s2 = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        const double fij = row[j];
        s0 += fij * b.c[0][j];
        s1 += fij * b.c[1][j];
        s2 += fij * b.c[2][j];
      }
      const DVec3 updated = system.emission[i] + system.reflectance[i] * DVec3(s0, s1, s2);
      for (int c = 0; c < 3; ++c) b.c[c][i] = updated[c];
      current[i] = updated;
    }
    detail::reportState(options, clock, k + 1, current, {}, solution);
  }
  solution.radiosity = std::move(current);
  detail::finish(solution, options, "gauss-seidel");
  return solution;
}

}  // namespace penumbra
