#pragma once
// Every CUDA runtime call goes through CUDA_CHECK (cub's habit): a failure
// becomes one Error naming file(line), the call as written and CUDA's own
// words, returned from the enclosing function, which returns Status or
// Result<T>. Nothing throws, nothing aborts; the caller decides. Include this
// from cuda/*.cu and cuda/*.cpp only: it brings in the CUDA runtime header.
#include <cuda_runtime_api.h>

#include "engine/status.h"

namespace penumbra::cuda {

/// "cuda/smoke.cu(57): cudaMalloc(&memory, bytes) failed: out of memory (cudaErrorMemoryAllocation)"
Error cudaCallError(cudaError_t status, const char* call, const char* file, int line);

/// For the few places that can not return an Error (destructors freeing
/// memory): logs the same line as an error and carries on.
void logCudaCallError(cudaError_t status, const char* call, const char* file, int line);

}  // namespace penumbra::cuda

#define PN_CUDA_CHECK_AS(call, text)                                                       \
  do {                                                                                     \
    const cudaError_t pnCudaStatus = (call);                                               \
    if (pnCudaStatus != cudaSuccess) {                                                     \
      return ::penumbra::cuda::cudaCallError(pnCudaStatus, text, __FILE__, __LINE__);      \
    }                                                                                      \
  } while (0)

/// Returns the Error from the enclosing function when `call` fails.
#define CUDA_CHECK(call) PN_CUDA_CHECK_AS(call, #call)

/// Logs a failure of `call` and goes on; for cleanup paths only.
#define CUDA_CHECK_LOG(call)                                                               \
  do {                                                                                     \
    const cudaError_t pnCudaStatus = (call);                                               \
    if (pnCudaStatus != cudaSuccess) {                                                     \
      ::penumbra::cuda::logCudaCallError(pnCudaStatus, #call, __FILE__, __LINE__);         \
    }                                                                                      \
  } while (0)

/// After a kernel launch: a bad launch configuration shows at once. Kernels
/// run asynchronously, so a fault inside one would otherwise surface at some
/// later, unrelated call; debug builds wait for the kernel here so that the
/// message names the kernel that failed.
#if defined(NDEBUG)
#define CUDA_CHECK_LAUNCH(kernel) PN_CUDA_CHECK_AS(cudaGetLastError(), "launch of " #kernel)
#else
#define CUDA_CHECK_LAUNCH(kernel)                                              \
  do {                                                                         \
    PN_CUDA_CHECK_AS(cudaGetLastError(), "launch of " #kernel);                \
    PN_CUDA_CHECK_AS(cudaDeviceSynchronize(), "execution of " #kernel);        \
  } while (0)
#endif
