#pragma once
// Solvers of B = E + rho F B (system.h states the equation and the reading of
// F's indices). All stop when the relative residual
//     ||B - E - rho F B|| / ||B||      (2-norms over every element and channel)
// falls below the tolerance, or at the iteration limit with a warning.
//
//   jacobi        B <- E + rho F B; rows in parallel. One matrix-vector
//                 product per iteration, which also gives the residual of the
//                 previous iterate, so the B returned is the one whose residual
//                 was measured.
//   gauss-seidel  the same sweep in place, rows in order (sequential); one
//                 more product per iteration measures the residual.
//   southwell     progressive refinement (Cohen et al. 1988): the element with
//                 the most unshot power shoots it with column i of F. One
//                 iteration is n shots, the work of one Jacobi sweep. Columns
//                 come from a dense F or from rows computed on demand in O(n)
//                 memory (see OnDemandColumns); without a dense F the residual
//                 reported is the upper bound sqrt(sum_c max_j dB_jc^2 sum_i
//                 rho_ic^2), since rows of F sum to at most 1.
//
// The unshot column of a report is the unshot power over the emitted power
// (southwell only).
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/cancel.h"
#include "engine/status.h"
#include "radiosity/form_factors.h"
#include "radiosity/system.h"

namespace penumbra {

struct IterationReport {
  int iteration;
  double residual;
  double unshot;   // NaN where it does not apply
  double seconds;  // since the solve began
};

/// Where a solve stands after an iteration: what continuing it needs
/// (radiosity/checkpoint.h keeps it in a file). A view of the solver's own
/// vectors, valid during the call it is passed to.
struct SolveStateView {
  /// The iterate's number; a solve continued from it measures its residual
  /// again and goes on from there.
  int iteration = 0;
  double seconds = 0.0;  // of solving so far, over every run that led here
  std::span<const DVec3> radiosity;
  std::span<const DVec3> unshot;             // southwell's dB; empty for the other solvers
  std::span<const IterationReport> reports;  // the rows before `iteration`
};

/// An iterate to begin from instead of B = E (and, for southwell, unshot = E):
/// a solve stopped at iteration k continues from its B_k, numbering on from k
/// and keeping the earlier report rows. Jacobi and Gauss-Seidel then make the
/// same iterates, bit for bit, and stop at the same iteration as a solve that
/// was never stopped; southwell stopped between shots reaches the same
/// solution within the tolerance in a different number of shots.
struct SolveStart {
  int iteration = 0;
  double seconds = 0.0;
  std::vector<DVec3> radiosity;
  std::vector<DVec3> unshot;
  std::vector<IterationReport> reports;
  SolveStateView view() const { return {iteration, seconds, radiosity, unshot, reports}; }
};

struct SolveOptions {
  double tolerance = 1e-4;
  int maxIterations = 1000;
  /// Called after every iteration (and once for the starting guess, iteration 0).
  std::function<void(const IterationReport&)> onIteration;
  /// Looked at after every iteration: once requested, the solve returns the
  /// iterate it has (the one whose residual was last measured), marked cancelled.
  const CancelToken* cancel = nullptr;
  /// Begin here instead of from the emission; its sizes must be the system's.
  const SolveStart* start = nullptr;
  /// Called with every new iterate, before its residual is measured: where
  /// periodic checkpoints are taken. Not called by the GPU and hierarchical solves.
  std::function<void(const SolveStateView&)> onState;
};

struct Solution {
  std::vector<DVec3> radiosity;  // B per element
  /// Southwell's ambient term for display of unconverged results: show
  /// B_i + rho_i * ambient. Zero for the other solvers.
  DVec3 ambient{0.0};
  int iterations = 0;
  double residual = 0.0;
  bool residualIsBound = false;  // southwell without a dense F
  bool converged = false;
  bool cancelled = false;        // stopped by SolveOptions::cancel
  std::string warning;           // set when the iteration limit or a cancellation stopped the solve
  std::vector<IterationReport> reports;
  std::vector<DVec3> unshot;     // southwell's dB at the end; empty for the other solvers
};

/// What continuing `solution` needs: its last iterate (the one returned).
SolveStateView stateOf(const Solution& solution);

/// Column i of F on request (F_ji for every j: what each element gathers of
/// i's radiosity), the coefficients progressive refinement shoots with.
class FormFactorColumns {
 public:
  virtual ~FormFactorColumns() = default;
  virtual std::size_t size() const = 0;
  virtual void column(std::size_t i, std::span<double> out) = 0;
  /// The dense matrix when there is one: it gives exact residuals.
  virtual const FormFactorMatrix* dense() const { return nullptr; }
};

/// Columns read from a dense F: Southwell then solves exactly the system
/// Jacobi and Gauss-Seidel solve, reciprocal or not.
class DenseColumns final : public FormFactorColumns {
 public:
  explicit DenseColumns(const FormFactorMatrix& f) : f_(f) {}
  std::size_t size() const override { return f_.size(); }
  void column(std::size_t i, std::span<double> out) override;
  const FormFactorMatrix* dense() const override { return &f_; }

 private:
  const FormFactorMatrix& f_;
};

/// Computes row i when asked and turns it into the column by reciprocity,
/// F_ji = A_i F_ij / A_j: O(n) memory, one row's cost per shot. Where the
/// method's F is not reciprocal (hemicube, raycast) this solves the system of
/// the reciprocal F, the classic progressive-refinement reading.
class OnDemandColumns final : public FormFactorColumns {
 public:
  OnDemandColumns(const FormFactorMethod& method, std::span<const double> area)
      : method_(method), area_(area), row_(area.size()) {}
  std::size_t size() const override { return area_.size(); }
  void column(std::size_t i, std::span<double> out) override;
  const FormFactorCounters& counters() const { return counters_; }
  std::uint64_t rowsComputed() const { return rowsComputed_; }
  /// The per-row checks over the rows computed so far (reciprocity needs
  /// pairs of rows, so it is not checked on this path).
  const FormFactorChecks& checks() const { return checks_; }

 private:
  const FormFactorMethod& method_;
  std::span<const double> area_;
  std::vector<float> row_;
  FormFactorCounters counters_;
  FormFactorChecks checks_;
  std::uint64_t rowsComputed_ = 0;
};

/// Refuses systems with no steady state: an element that reflects all it
/// receives in some channel (rho_i * rowSum_i >= 1 - 1e-6), as rho = 1 in a
/// closed scene does, or form-factor rows summing past 1 / rho. The message
/// names the element with the largest rho * rowSum (with its patch and
/// centroid when `mesh` is given), its row sum and reflectance, and the fix:
/// a lower reflectance where the row sum is 1, better form factors where it
/// is above 1.
Status checkSolvable(const RadiositySystem& system, const FormFactorMatrix& f, const RadiosityMesh* mesh = nullptr);

Result<Solution> solveJacobi(const RadiositySystem& system, const FormFactorMatrix& f, const SolveOptions& options);
Result<Solution> solveGaussSeidel(const RadiositySystem& system, const FormFactorMatrix& f,
                                  const SolveOptions& options);
Result<Solution> solveSouthwell(const RadiositySystem& system, FormFactorColumns& columns,
                                const SolveOptions& options);

/// ||B - E - rho F B|| / ||B||; 0 when B and E are both zero.
double relativeResidual(const RadiositySystem& system, const FormFactorMatrix& f, std::span<const DVec3> b);

/// B_i + rho_i * ambient: what to display of an unconverged progressive solution.
std::vector<DVec3> displayRadiosity(const RadiositySystem& system, const Solution& solution);

}  // namespace penumbra
