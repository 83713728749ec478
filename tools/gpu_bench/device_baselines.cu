#include "device_baselines.h"

#include <cuda_runtime_api.h>

#include <algorithm>
#include <vector>

#if defined(PENUMBRA_HAVE_CUBLAS)
#include <cublas_v2.h>
#endif

namespace penumbra::cuda {

namespace {

/// Random-looking, never zero: timing on zeros can flatter a kernel.
__global__ void fillKernel(float* p, std::size_t count, unsigned seed) {
  for (std::size_t i = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x; i < count;
       i += std::size_t(gridDim.x) * blockDim.x) {
    unsigned h = unsigned(i) * 2654435761u ^ seed;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    p[i] = 1e-5f + float(h & 0xFFFFFF) * 0x1p-24f * 1e-4f;
  }
}

template <class Launch>
double medianMs(int warmup, int repeats, const Launch& launch, std::string& error) {
  cudaEvent_t a, b;
  cudaEventCreate(&a);
  cudaEventCreate(&b);
  for (int i = 0; i < warmup; ++i) launch();
  std::vector<float> ms;
  for (int i = 0; i < repeats; ++i) {
    cudaEventRecord(a);
    launch();
    cudaEventRecord(b);
    cudaEventSynchronize(b);
    float t = 0.0f;
    cudaEventElapsedTime(&t, a, b);
    ms.push_back(t);
  }
  cudaEventDestroy(a);
  cudaEventDestroy(b);
  if (const cudaError_t e = cudaGetLastError(); e != cudaSuccess) {
    error = cudaGetErrorString(e);
    return -1.0;
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

double measureCopyBandwidth(std::size_t bytes, std::string& error) {
  void *src = nullptr, *dst = nullptr;
  if (cudaMalloc(&src, bytes) != cudaSuccess || cudaMalloc(&dst, bytes) != cudaSuccess) {
    error = "cudaMalloc failed";
    cudaFree(src);
    return -1.0;
  }
  fillKernel<<<1024, 256>>>(static_cast<float*>(src), bytes / sizeof(float), 1u);
  const double ms = medianMs(3, 20, [&] { cudaMemcpyAsync(dst, src, bytes, cudaMemcpyDeviceToDevice); }, error);
  cudaFree(src);
  cudaFree(dst);
  return ms > 0.0 ? 2.0 * double(bytes) / (ms * 1e6) : -1.0;
}

double measureSgemmMs(std::size_t n, std::string& error) {
#if defined(PENUMBRA_HAVE_CUBLAS)
  float *f = nullptr, *b = nullptr, *c = nullptr;
  if (cudaMalloc(&f, n * n * sizeof(float)) != cudaSuccess || cudaMalloc(&b, 3 * n * sizeof(float)) != cudaSuccess ||
      cudaMalloc(&c, 3 * n * sizeof(float)) != cudaSuccess) {
    error = "cudaMalloc failed";
    cudaFree(f);
    cudaFree(b);
    return -1.0;
  }
  fillKernel<<<1024, 256>>>(f, n * n, 2u);
  fillKernel<<<1024, 256>>>(b, 3 * n, 3u);
  cublasHandle_t handle = nullptr;
  if (cublasCreate(&handle) != CUBLAS_STATUS_SUCCESS) {
    error = "cublasCreate failed";
    return -1.0;
  }
  const float one = 1.0f, zero = 0.0f;
  const int m = int(n);
  // F is row-major, which cuBLAS reads as F^T column-major: C = op(F^T) B with op = transpose.
  cublasStatus_t status = CUBLAS_STATUS_SUCCESS;
  const double ms = medianMs(3, 20, [&] {
    status = cublasSgemm(handle, CUBLAS_OP_T, CUBLAS_OP_N, m, 3, m, &one, f, m, b, m, &zero, c, m);
  }, error);
  if (status != CUBLAS_STATUS_SUCCESS) error = "cublasSgemm failed";
  cublasDestroy(handle);
  cudaFree(f);
  cudaFree(b);
  cudaFree(c);
  return status == CUBLAS_STATUS_SUCCESS ? ms : -1.0;
#else
  (void)n;
  error = "built without cuBLAS";
  return -1.0;
#endif
}

}  // namespace penumbra::cuda
