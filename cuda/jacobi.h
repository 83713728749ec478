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
//
// Several GPUs: the rows are split into equal blocks, one per GPU;
// each GPU holds its block of rows of F and the whole of B, computes its rows
// of B_{k+1} and the blocks are exchanged after every iteration (NCCL
// all-gather when libnccl can be loaded and the GPUs are distinct, else
// cudaMemcpyPeerAsync). A row is computed by the same kernel with the same
// lanes over the same columns whichever GPU holds it, so a split changes no
// arithmetic: B is bit-identical to the one-GPU B (the residual's sums are
// added in another order).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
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
  /// GPUs the rows are split over; 0 = every visible one (see selectDevices).
  int gpus = 1;
  /// > 0: that many "virtual" GPUs, all of them device 0, so that a split can
  /// be tested on a machine with one GPU (PENUMBRA_FORCE_GPUS=N does the same).
  int forceVirtualGpus = 0;
  /// Exchange by cudaMemcpyPeerAsync even where NCCL could be used.
  bool disableNccl = false;
  /// Called at every iteration whose residual was computed (iteration, residual).
  std::function<void(int, double)> onResidual;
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
  std::vector<double> historySeconds;  // host clock since the first launch, when each was read
  double msPerIteration = 0.0;         // device time over all iterations, cudaEvent timing
  double matrixBytes = 0.0;            // bytes of F read per iteration (padding included), all GPUs
  std::vector<int> devices;            // the CUDA device of each GPU the rows were split over
  /// How the B blocks travelled between GPUs: "none" (one GPU), "nccl all-gather",
  /// "peer copies (P2P)", "peer copies (through the host)" or "copies on one device (virtual GPUs)";
  /// with the reason NCCL was not used where it was not.
  std::string exchange;
};

/// The CUDA devices of a solve on `gpus` GPUs (0: all visible). With
/// forceVirtualGpus or PENUMBRA_FORCE_GPUS=N set: N entries of device 0
/// (gpus = 0 takes all N). An Error when fewer devices are visible than asked.
Result<std::vector<int>> selectDevices(int gpus, int forceVirtualGpus = 0);

/// Solves B = E + rho F B by Jacobi from B_0 = E. F is row-major n x n; rho
/// and emission are channel-planar (3n values, channel c of element i at c * n + i).
Result<JacobiResult> solveJacobiOnDevice(const float* f, std::size_t n, const float* rho, const float* emission,
                                         const JacobiOptions& options);

}  // namespace penumbra::cuda
