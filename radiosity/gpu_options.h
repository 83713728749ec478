#pragma once
// What `--device cuda` changes in a radiosity solve: the Jacobi iterations run
// on the GPU(s) (radiosity/gpu_solver.h) and, for the raycast method, the
// visibility rays are traced by the GPU traversal (radiosity/gpu_form_factors.h).
#include <cstddef>

#include "cuda/jacobi.h"

namespace penumbra {

struct GpuOptions {
  cuda::MatrixPrecision precision = cuda::MatrixPrecision::Float;  // how F is stored on the device
  int gpus = 0;              // rows of F split over this many GPUs; 0 = every visible one
  int forceVirtualGpus = 0;  // > 0: that many GPUs, all device 0 (testing; PENUMBRA_FORCE_GPUS=N does the same)
  int residualEvery = 4;     // the residual (and a report row) every k iterations, computed on the device
  bool disableNccl = false;  // exchange B blocks by peer copies even where NCCL loads
  /// Visibility rays per batch sent to a GPU (about 32 bytes each on the host and the device).
  std::size_t raysPerBatch = std::size_t(1) << 22;
  /// Trace the form factors' rays with the same traversal on the CPU (cuda/host_trace), not on a GPU:
  /// validates the GPU path on machines without one.
  bool traceOnHost = false;
};

}  // namespace penumbra
