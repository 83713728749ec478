#pragma once
// Pieces the solvers share (internal to radiosity/): the gather product, norms,
// the clock and the bookkeeping of reports and the iteration limit.
#include <chrono>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "radiosity/gather_kernels.h"
#include "radiosity/solver.h"

namespace penumbra::detail {

/// B split by channel, so the gather loop reads three contiguous arrays.
struct ChannelVectors {
  std::vector<double> c[3];
  explicit ChannelVectors(std::size_t n) : c{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)} {}
  void assign(std::span<const DVec3> v);
  DVec3 at(std::size_t i) const { return {c[0][i], c[1][i], c[2][i]}; }
};

/// out_i = sum_j F_ij b_j, rows in parallel, with the fastest kernel this CPU
/// runs; every kernel gives the same bits (gather_kernels.h).
void gather(const FormFactorMatrix& f, const ChannelVectors& b, std::vector<DVec3>& out);
/// The same with a chosen kernel (which must be gatherPathSupported).
void gather(const FormFactorMatrix& f, const ChannelVectors& b, std::vector<DVec3>& out, GatherPath path);
double norm(std::span<const DVec3> v);
/// ||E + rho G - B|| with G = F B already gathered.
double residualNorm(const RadiositySystem& s, std::span<const DVec3> gathered, std::span<const DVec3> b);

/// Seconds of solving, counted on from a continued solve's.
class SolveClock {
 public:
  SolveClock() = default;
  explicit SolveClock(const SolveOptions& options) : before_(options.start ? options.start->seconds : 0.0) {}
  explicit SolveClock(double before) : before_(before) {}
  double seconds() const {
    return before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double before_ = 0.0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// The first iterate: options.start's (its report rows copied into
/// `solution`), or B = E and unshot = E; the iteration it has. An Error when
/// the start's sizes are not the system's, or `unshot` is asked for and the
/// start has none.
Result<int> beginAt(const RadiositySystem& system, const SolveOptions& options, Solution& solution,
                    std::vector<DVec3>& b, std::vector<DVec3>* unshot = nullptr);
/// Passes the state after `iteration` to options.onState.
void reportState(const SolveOptions& options, const SolveClock& clock, int iteration, std::span<const DVec3> b,
                 std::span<const DVec3> unshot, const Solution& solution);

/// Records a report row and passes it to the caller's callback.
void record(Solution& solution, const SolveOptions& options, const IterationReport& report);
/// Whether options.cancel asks the solve to stop; marks the solution cancelled.
inline bool stopRequested(const SolveOptions& options, Solution& solution) {
  solution.cancelled = solution.cancelled || (options.cancel && options.cancel->requested());
  return solution.cancelled;
}
/// Sets converged or the iteration-limit warning (also logged) at the end of a solve.
void finish(Solution& solution, const SolveOptions& options, const std::string& solver);
/// The start of every solver: an Error for a system checkSolvable refuses
/// (with a dense F to check; rows on demand have none), the solution B = 0,
/// converged at iteration 0, for a system without emission; or nothing: solve.
std::optional<Result<Solution>> refusedOrTrivial(const RadiositySystem& system, const FormFactorMatrix* dense,
                                                 const SolveOptions& options);

}  // namespace penumbra::detail
