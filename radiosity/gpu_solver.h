#pragma once
// Jacobi on the GPU(s): radiosity/jacobi.cpp's iteration (B_0 = E, stop at the
// first B_k whose relative residual is below the tolerance and return B_k)
// run by cuda/jacobi.h, with F in float, half or bfloat16. The residual is
// computed on the device every gpu.residualEvery iterations (and at the
// limit), so Solution::reports holds those iterations only; the solve can
// therefore stop up to residualEvery - 1 iterations later than the CPU's.
#include <optional>
#include <string>

#include "engine/stats.h"
#include "engine/status.h"
#include "radiosity/gpu_options.h"
#include "radiosity/solver.h"
#include "radiosity/system.h"

namespace penumbra {

/// One Error for no device, too few devices or a device failure. Records
/// gpu.* figures into `stats` when given (device, count, exchange,
/// precision, ms per iteration, matrix bytes per second).
Result<Solution> solveJacobiOnGpu(const RadiositySystem& system, const FormFactorMatrix& f, const SolveOptions& options,
                                  const GpuOptions& gpu, Stats* stats = nullptr);

/// Whether a solve with `solver` can run on the GPU(s) `gpu` asks for: the
/// solver must be jacobi and the devices there; one Error saying which is not.
Status checkGpuSolve(SolverKind solver, const GpuOptions& gpu);

/// "float", "half" or "bf16" to the precision; nullopt for anything else.
std::optional<cuda::MatrixPrecision> parseMatrixPrecision(const std::string& name);

}  // namespace penumbra
