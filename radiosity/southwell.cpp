// Progressive refinement by Southwell iteration (Cohen, Chen, Wallace and
// Greenberg 1988). Every element keeps its unshot radiosity dB; the element
// with the most unshot power A_i sum_c dB_ic shoots it: each j receives
//     rho_j F_ji dB_i
// (from a dense F's column, or from row i through reciprocity; see
// OnDemandColumns). Then B = E + rho F (B - dB) holds throughout, so the
// residual is exactly rho F dB.
//
// The ambient term estimates the light not yet shot, for display: the unshot
// power spread over the whole area and bounced by the average reflectance,
//     ambient = sum_j A_j dB_j / sum_j A_j / (1 - rho_avg).
#include <algorithm>
#include <cmath>
#include <limits>

#include "radiosity/solver.h"
#include "radiosity/solver_common.h"

namespace penumbra {
namespace {

double power(const DVec3& v) { return v.x + v.y + v.z; }

}  // namespace

Result<Solution> solveSouthwell(const RadiositySystem& system, FormFactorColumns& columns,
                                const SolveOptions& options) {
  const FormFactorMatrix* dense = columns.dense();
  if (auto early = detail::refusedOrTrivial(system, dense, options)) return std::move(*early);
  Solution solution;
  const std::size_t n = system.size();
  detail::SolveClock clock(options);
  std::vector<DVec3> b, unshot, gathered;
  const Result<int> first = detail::beginAt(system, options, solution, b, &unshot);
  if (!first) return first.error();
  std::vector<double> column(n);
  detail::ChannelVectors channels(n);

  double totalArea = 0.0, emitted = 0.0;
  DVec3 areaReflectance(0.0), reflectanceSquares(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    totalArea += system.area[i];
    areaReflectance += system.area[i] * system.reflectance[i];
    reflectanceSquares += system.reflectance[i] * system.reflectance[i];
    emitted += system.area[i] * power(system.emission[i]);
  }
  const DVec3 averageReflectance = areaReflectance / totalArea;
  const DVec3 interreflection = 1.0 / glm::max(DVec3(1.0) - averageReflectance, DVec3(1e-12));
  solution.residualIsBound = dense == nullptr;

  for (int k = first.value();; ++k) {
    double unshotPower = 0.0;
    DVec3 unshotArea(0.0), largest(0.0);
    for (std::size_t i = 0; i < n; ++i) {
      unshotPower += system.area[i] * power(unshot[i]);
      unshotArea += system.area[i] * unshot[i];
      largest = glm::max(largest, unshot[i]);
    }
    if (dense) {
      channels.assign(b);
      detail::gather(*dense, channels, gathered);
      solution.residual = detail::residualNorm(system, gathered, b) / detail::norm(b);
    } else {
      solution.residual = std::sqrt(glm::dot(largest * largest, reflectanceSquares)) / detail::norm(b);
    }
    solution.ambient = interreflection * unshotArea / totalArea;
    solution.iterations = k;
    detail::record(solution, options, {k, solution.residual, unshotPower / emitted, clock.seconds()});
    if (solution.residual < options.tolerance || k >= options.maxIterations || detail::stopRequested(options, solution))
      break;

    for (std::size_t shot = 0; shot < n; ++shot) {
      // A shot can cost a row of F; the loop's top then measures and reports the iterate and stops.
      if (options.cancel && options.cancel->requested()) break;
      std::size_t shooter = 0;
      double most = -1.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double p = system.area[i] * power(unshot[i]);
        if (p > most) {
          most = p;
          shooter = i;
        }
      }
      if (most <= 0.0) break;
      columns.column(shooter, column);
      const DVec3 shooting = unshot[shooter];
      unshot[shooter] = DVec3(0.0);
      for (std::size_t j = 0; j < n; ++j) {
        if (column[j] == 0.0 || j == shooter) continue;
        const DVec3 received = system.reflectance[j] * column[j] * shooting;
        b[j] += received;
        unshot[j] += received;
      }
    }
    detail::reportState(options, clock, k + 1, b, unshot, solution);
  }
  solution.radiosity = std::move(b);
  solution.unshot = std::move(unshot);
  detail::finish(solution, options, "southwell");
  return solution;
}

}  // namespace penumbra
