#pragma once
// The double-precision reference the device Jacobi is held to, and the random
// systems it is tested on. Plain C++; threads over rows, so that the 32k
// systems of tools/gpu_bench/gpu_validate.cpp stay quick on a many-core host.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra::cuda {

/// A random radiosity-like system: F row-major n x n with entries in [0, 1),
/// each row scaled to sum to a random value in [0.5, 0.95] (so rho F has
/// spectral radius below 0.95), rho in [0.2, 0.9] and E sparse (one element
/// in 16 emits) and positive, both channel-planar (c * n + i).
struct RandomSystem {
  std::size_t n = 0;
  std::vector<float> f;
  std::vector<float> rho;
  std::vector<float> emission;
};
RandomSystem makeRandomSystem(std::size_t n, std::uint64_t seed);

struct ReferenceSolution {
  std::vector<double> radiosity;  // channel-planar
  std::vector<double> history;    // the residual of every iterate B_0, B_1, ...
  int iterations = 0;
};

/// radiosity/jacobi.cpp's iteration in double on the float inputs: B_0 = E,
/// residual_k = ||B_{k+1} - B_k|| / ||B_k||, stop at the first k whose
/// residual is below tolerance (or k = maxIterations) and return B_k.
ReferenceSolution solveJacobiReference(const RandomSystem& system, double tolerance, int maxIterations);

/// ||a - b|| / ||b|| over all channels.
double relativeL2(const std::vector<float>& a, const std::vector<double>& b);

}  // namespace penumbra::cuda
