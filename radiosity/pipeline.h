#pragma once
// The whole radiosity solve of a scene in one call, for the CLI and for
// programs that embed the library: mesh, form factors (dense, or rows on
// demand when the dense matrix would not fit and the solver can do without),
// the checks on F, the solve, and the figures of the run.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "engine/diagnostics.h"
#include "engine/scene.h"
#include "engine/stats.h"
#include "engine/status.h"
#include "radiosity/form_factors.h"
#include "radiosity/gpu_options.h"
#include "radiosity/hierarchical.h"
#include "radiosity/mesher.h"
#include "radiosity/solver.h"
#include "radiosity/system.h"

namespace penumbra {

struct RadiosityOptions {
  RadiositySettings settings;  // the scene's radiosity section with the command line's overrides
  std::uint64_t seed = 1;
  /// The memory F may use; nullopt reads MemAvailable (80% of it is used).
  std::optional<double> availableBytes;
  /// Keep F after the solve (for --matrix); forces the dense path.
  bool keepMatrix = false;
  /// Jacobi only: measure this machine's read bandwidth after the solve and
  /// report seconds per iteration against n^2 * 4 bytes over it.
  bool measureBandwidth = false;
  /// Called after every solver iteration.
  std::function<void(const IterationReport&)> onIteration;
  /// Once requested, the CPU solvers stop after the current iteration and the
  /// result holds that iterate (solution.cancelled). The form factors are
  /// finished first; the GPU Jacobi solve does not look at it.
  const CancelToken* cancel = nullptr;
  /// Continue a stopped solve from this iterate (radiosity/checkpoint.h)
  /// instead of B = E; the mesh and F are made again. CPU jacobi,
  /// gauss-seidel and southwell without adaptive subdivision only.
  const SolveStart* start = nullptr;
  /// Called with every new iterate (SolveOptions::onState); the same solves only.
  std::function<void(const SolveStateView&)> onState;
  /// The same two for --solver hierarchical (radiosity/hierarchical.h,
  /// HierarchicalState); the others ignore them.
  const HierarchicalState* hierarchicalStart = nullptr;
  std::function<void(const HierarchicalState&)> onHierarchicalState;
  /// Progress on stderr while it is a terminal: the open-area and form-factor
  /// bars (rows done, rate, time left) and the solve's status line (iteration,
  /// residual against the tolerance). Off for library callers unless asked.
  bool showProgress = false;
  /// Solve on this mesh instead of meshing the scene (adaptive subdivision's
  /// passes); the scene still gives materials and visibility.
  const RadiosityMesh* mesh = nullptr;
  /// "cpu", or "cuda": the Jacobi solve on the GPU(s) (radiosity/gpu_solver.h)
  /// and the raycast method's visibility rays traced there (radiosity/gpu_form_factors.h).
  std::string device = "cpu";
  GpuOptions gpu;
  /// Solve for the open part of elements partly inside solids or behind
  /// one-sided canopies (radiosity/open_area.h; analytic and raycast only).
  /// Off gives the plain constant-element system, whose straddling elements leak.
  bool restrictToOpenArea = true;
};

struct RadiosityResult {
  RadiosityMesh mesh;
  RadiositySystem system;
  std::optional<FormFactorMatrix> formFactors;  // absent on the on-demand path or unless kept
  std::optional<FormFactorChecks> checks;       // absent on the on-demand path
  Solution solution;
  /// Per element, the irradiance of light that has bounced at least once
  /// (render_integrators.h's H_ind), where the solver gives it without F
  /// (hierarchical); empty otherwise.
  std::vector<DVec3> indirectIrradiance;
  Stats stats;
  /// --solver hierarchical with onHierarchicalState: the state it ended in.
  std::optional<HierarchicalState> hierarchicalState;
};

/// Runs everything; settings outside their limits, a matrix too large for the
/// memory, a system with no steady state or an Embree failure gives one Error.
/// With settings.adaptiveThreshold > 0 (and no options.mesh) it refines and
/// solves again (radiosity/adaptive.h).
Result<RadiosityResult> solveRadiosity(const Scene& scene, const RadiosityOptions& options, Diagnostics& diagnostics);

/// The mesh solveRadiosity solves on when given none: the scene's with the
/// settings' limits, with a bar over its solids when options.showProgress.
RadiosityMesh meshForSolve(const Scene& scene, const RadiosityOptions& options, Diagnostics& diagnostics);

/// Power balance of a solution, per channel (W when the scene is in metres):
/// emitted = absorbed + escaped when F is reciprocal and the solve exact.
struct EnergyBalance {
  DVec3 emitted{0.0};   // sum_i A_i E_i
  DVec3 absorbed{0.0};  // sum_j (1 - rho_j) * (power arriving at j = sum_i A_i B_i F_ij)
  DVec3 escaped{0.0};   // sum_i A_i B_i (1 - sum_j F_ij): leaves through openings or onto back faces
};
EnergyBalance energyBalance(const RadiositySystem& system, const FormFactorMatrix& f, std::span<const DVec3> b);

/// The CSV files of the CLI contract (docs/outputs.md), header row first.
std::string patchesCsv(const RadiosityMesh& mesh, const RadiositySystem& system, std::span<const DVec3> b);
std::string matrixCsv(const FormFactorMatrix& f);
std::string reportCsv(const Solution& solution);

}  // namespace penumbra
