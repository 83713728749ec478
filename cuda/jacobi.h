#pragma once
// Jacobi radiosity on the CUDA device: B <- E + rho * (F B) for the three
// colour channels, reading F once per iteration. Plain C++: no CUDA header.
//
// One warp computes four rows: each lane loads 16 bytes of each of the four
// rows per step (four floats, or eight half / bfloat16 values), the matching
// slice of the three channels of B once for all four rows, and the four
// rows' 12 sums are reduced across the warp at the end. F is the only large
// stream; B (12 bytes per column) stays in L1/L2. Iterations are queued back
// to back; every `residualEvery`-th iteration the kernel also accumulates
// ||B_{k+1} - B_k||^2 and ||B_k||^2 on the device, the one value the host reads.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/status.h"

namespace penumbra::cuda {

/// How F is stored on the device. Half stores F times a power of two chosen
/// so that the largest entry sits near 2^14 (form factors of large systems
/// are far below half's smallest normal number); bfloat16 has float's range.
enum class MatrixPrecision : std::uint8_t { Float, Half, BFloat16 };

const char* matrixPrecisionName(MatrixPrecision precision);

struct JacobiOptions {
  double tolerance = 1e-6;  // on ||B_{k+1} - B_k|| / ||B_k||, the CPU solver's residual
  int maxIterations = 1000;
  int residualEvery = 4;  // k: the residual is computed at iterations 0, k, 2k, ... and at the limit
  MatrixPrecision precision = MatrixPrecision::Float;
};

struct JacobiResult {
  /// B per channel: radiosity[c * n + i] is channel c of element i. As
  /// radiosity/jacobi.cpp, the iterate whose residual met the tolerance.
  std::vector<float> radiosity;
  int iterations = 0;
  double residual = 0.0;
  bool converged = false;
  std::vector<int> historyIterations;  // the iterations at which the residual was computed
  std::vector<double> history;         // and its values
  double msPerIteration = 0.0;         // device time over all iterations, cudaEvent timing
  double matrixBytes = 0.0;            // bytes of F read per iteration (padding included)
};

/// Solves B = E + rho F B by Jacobi from B_0 = E. F is row-major n x n; rho
/// and emission are channel-planar (3n values, channel c of element i at c * n + i).
Result<JacobiResult> solveJacobiOnDevice(const float* f, std::size_t n, const float* rho, const float* emission,
                                         const JacobiOptions& options);

}  // namespace penumbra::cuda
