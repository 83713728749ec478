#include "radiosity/gpu_solver.h"

#include <fmt/format.h>

#include <limits>
#include <optional>
#include <string>

#include "cuda/device.h"
#include "engine/setting_names.h"
#include "radiosity/solver_common.h"

namespace penumbra {

std::optional<cuda::MatrixPrecision> parseMatrixPrecision(const std::string& name) {
  for (cuda::MatrixPrecision p : {cuda::MatrixPrecision::Float, cuda::MatrixPrecision::Half,
                                  cuda::MatrixPrecision::BFloat16})
    if (name == cuda::matrixPrecisionName(p)) return p;
  return std::nullopt;
}

Status checkGpuSolve(SolverKind solver, const GpuOptions& gpu) {
  if (solver != SolverKind::Jacobi)
    return Error{"--device cuda solves with jacobi only (got --solver " + std::string(settingName(solver)) +
                 "); use --solver jacobi or --device cpu"};
  if (gpu.residualEvery < 1)
    return Error{fmt::format("the residual interval {} must be at least 1", gpu.residualEvery)};
  Result<std::vector<int>> devices = cuda::selectDevices(gpu.gpus, gpu.forceVirtualGpus);
  if (!devices) return Error{"--device cuda: " + devices.error().message};
  return {};
}

Result<Solution> solveJacobiOnGpu(const RadiositySystem& system, const FormFactorMatrix& f, const SolveOptions& options,
                                  const GpuOptions& gpu, Stats* stats) {
  if (auto early = detail::refusedOrTrivial(system, &f, options)) return std::move(*early);
  Solution solution;
  const std::size_t n = system.size();
  std::vector<float> rho(3 * n), emission(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      rho[std::size_t(c) * n + i] = float(system.reflectance[i][c]);
      emission[std::size_t(c) * n + i] = float(system.emission[i][c]);
    }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  detail::SolveClock clock;
  cuda::JacobiOptions device;
  device.tolerance = options.tolerance;
  device.maxIterations = options.maxIterations;
  device.residualEvery = gpu.residualEvery;
  device.precision = gpu.precision;
  device.gpus = gpu.gpus;
  device.forceVirtualGpus = gpu.forceVirtualGpus;
  device.disableNccl = gpu.disableNccl;
  device.onResidual = [&](int k, double residual) { detail::record(solution, options, {k, residual, nan, clock.seconds()}); };
  const Result<cuda::JacobiResult> solved = cuda::solveJacobiOnDevice(f.row(0).data(), n, rho.data(), emission.data(), device);
  if (!solved) return Error{"--device cuda: " + solved.error().message};
  const cuda::JacobiResult& r = solved.value();
  solution.radiosity.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    solution.radiosity[i] = DVec3(r.radiosity[i], r.radiosity[n + i], r.radiosity[2 * n + i]);
  solution.iterations = r.iterations;
  solution.residual = r.residual;
  detail::finish(solution, options, "jacobi (cuda)");

  if (stats) {
    stats->set("gpu.device", cuda::deviceDescription(r.devices.empty() ? 0 : r.devices.front()));
    stats->set("gpu.count", std::int64_t(r.devices.size()));
    stats->set("gpu.exchange", r.exchange);
    stats->set("gpu.matrix_precision", std::string(cuda::matrixPrecisionName(gpu.precision)));
    stats->set("gpu.residual_every", std::int64_t(gpu.residualEvery));
    stats->set("gpu.ms_per_iteration", r.msPerIteration);
    if (r.msPerIteration > 0.0) stats->set("gpu.matrix_bytes_per_second", r.matrixBytes / (r.msPerIteration * 1e-3));
  }
  return solution;
}

}  // namespace penumbra
