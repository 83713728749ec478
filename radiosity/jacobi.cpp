// Jacobi: B_{k+1} = E + rho F B_k from B_0 = E (or from a given B_k,
// SolveOptions::start). The product F B_k that makes
// B_{k+1} is also what the residual of B_k needs, so the solve stops as soon
// as B_k's residual is below the tolerance and returns B_k itself.
#include <limits>

#include "radiosity/solver.h"
#include "radiosity/solver_common.h"

namespace penumbra {

Result<Solution> solveJacobi(const RadiositySystem& system, const FormFactorMatrix& f, const SolveOptions& options) {
  if (auto early = detail::refusedOrTrivial(system, &f, options)) return std::move(*early);
  Solution solution;
  const std::size_t n = system.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  detail::SolveClock clock(options);
  std::vector<DVec3> b, gathered;
  const Result<int> first = detail::beginAt(system, options, solution, b);
  if (!first) return first.error();
  detail::ChannelVectors channels(n);
  for (int k = first.value();; ++k) {
    channels.assign(b);
    detail::gather(f, channels, gathered);
    solution.residual = detail::residualNorm(system, gathered, b) / detail::norm(b);
    solution.iterations = k;
    detail::record(solution, options, {k, solution.residual, nan, clock.seconds()});
    if (solution.residual < options.tolerance || k >= options.maxIterations || detail::stopRequested(options, solution))
      break;
    for (std::size_t i = 0; i < n; ++i) b[i] = system.emission[i] + system.reflectance[i] * gathered[i];
    detail::reportState(options, clock, k + 1, b, {}, solution);
  }
  solution.radiosity = std::move(b);
  detail::finish(solution, options, "jacobi");
  return solution;
}

}  // namespace penumbra
