#include "cuda/jacobi.h"

#include <cuda_bf16.h>
#include <cuda_fp16.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "cuda/check.h"
#include "cuda/device.h"
#include "cuda/device_buffer.h"

namespace penumbra::cuda {

namespace {

constexpr int kRowsPerWarp = 4;
constexpr int kWarpsPerBlock = 8;
constexpr int kWarpSize = 32;
/// Rows are padded to a multiple of this many columns (zeros in F and B), so
/// every lane's 16-byte load is in bounds and aligned, with no tail loop.
constexpr std::size_t kColumnPadding = 256;

/// 16 bytes of one row of F as floats.
template <class T>
struct Slice;

template <>
struct Slice<float> {
  static constexpr int kCount = 4;
  __device__ static void load(const float* p, float (&out)[kCount]) {
    const float4 v = __ldcs(reinterpret_cast<const float4*>(p));  // streamed: F is read once per iteration
    out[0] = v.x; out[1] = v.y; out[2] = v.z; out[3] = v.w;
  }
};

template <>
struct Slice<__half> {
  static constexpr int kCount = 8;
  __device__ static void load(const __half* p, float (&out)[kCount]) {
    const uint4 v = __ldcs(reinterpret_cast<const uint4*>(p));
    const unsigned words[4] = {v.x, v.y, v.z, v.w};
#pragma unroll
    for (int k = 0; k < 4; ++k) {
      __half2 h;
      memcpy(&h, &words[k], sizeof(h));
      const float2 f = __half22float2(h);
      out[2 * k] = f.x;
      out[2 * k + 1] = f.y;
    }
  }
};

template <>
struct Slice<__nv_bfloat16> {
  static constexpr int kCount = 8;
  __device__ static void load(const __nv_bfloat16* p, float (&out)[kCount]) {
    const uint4 v = __ldcs(reinterpret_cast<const uint4*>(p));
    const unsigned words[4] = {v.x, v.y, v.z, v.w};
#pragma unroll
    for (int k = 0; k < 4; ++k) {
      __nv_bfloat162 h;
      memcpy(&h, &words[k], sizeof(h));
      const float2 f = __bfloat1622float2(h);
      out[2 * k] = f.x;
      out[2 * k + 1] = f.y;
    }
  }
};

/// One Jacobi iteration for kRowsPerWarp rows per warp. b, emission and rho
/// are channel-planar with stride ld. sums (when not null) receives
/// ||bOut - bIn||^2 and ||bIn||^2 over the rows of this launch.
template <class T>
__global__ void __launch_bounds__(kWarpsPerBlock* kWarpSize)
    jacobiIteration(const T* __restrict__ f, int n, std::size_t ld, float matrixScale, const float* __restrict__ bIn,
                    float* __restrict__ bOut, const float* __restrict__ emission, const float* __restrict__ rho,
                    double* sums) {
  constexpr int kVec = Slice<T>::kCount;
  const int lane = int(threadIdx.x) & (kWarpSize - 1);
  const int warp = int(blockIdx.x) * kWarpsPerBlock + int(threadIdx.x) / kWarpSize;
  const int row0 = warp * kRowsPerWarp;
  if (row0 >= n) return;

  float sum[kRowsPerWarp][3] = {};
  const T* rows[kRowsPerWarp];
#pragma unroll
  for (int r = 0; r < kRowsPerWarp; ++r) rows[r] = f + std::size_t(min(row0 + r, n - 1)) * ld;  // clamped rows are discarded

#pragma unroll 2
  for (std::size_t col = std::size_t(lane) * kVec; col < ld; col += std::size_t(kWarpSize) * kVec) {
    float fr[kRowsPerWarp][kVec];
#pragma unroll
    for (int r = 0; r < kRowsPerWarp; ++r) Slice<T>::load(rows[r] + col, fr[r]);
    float b[3][kVec];
#pragma unroll
    for (int c = 0; c < 3; ++c)
#pragma unroll
      for (int q = 0; q < kVec; q += 4) {
        const float4 v = __ldg(reinterpret_cast<const float4*>(bIn + std::size_t(c) * ld + col + std::size_t(q)));
        b[c][q] = v.x; b[c][q + 1] = v.y; b[c][q + 2] = v.z; b[c][q + 3] = v.w;
      }
#pragma unroll
    for (int r = 0; r < kRowsPerWarp; ++r)
#pragma unroll
      for (int c = 0; c < 3; ++c)
#pragma unroll
        for (int q = 0; q < kVec; ++q) sum[r][c] = fmaf(fr[r][q], b[c][q], sum[r][c]);
  }

#pragma unroll
  for (int r = 0; r < kRowsPerWarp; ++r)
#pragma unroll
    for (int c = 0; c < 3; ++c)
#pragma unroll
      for (int offset = kWarpSize / 2; offset > 0; offset /= 2)
        sum[r][c] += __shfl_xor_sync(0xFFFFFFFFu, sum[r][c], offset);

  // Lane r * 3 + c writes channel c of row r: 12 lanes store at once.
  double change = 0.0, size = 0.0;
  if (lane < kRowsPerWarp * 3) {
    const int r = lane / 3, c = lane % 3;
    const int row = row0 + r;
    float gathered = 0.0f;
#pragma unroll
    for (int rr = 0; rr < kRowsPerWarp; ++rr)
#pragma unroll
      for (int cc = 0; cc < 3; ++cc)
        if (rr == r && cc == c) gathered = sum[rr][cc];
    if (row < n) {
      const std::size_t i = std::size_t(c) * ld + std::size_t(row);
      const float next = emission[i] + rho[i] * (gathered * matrixScale);
      bOut[i] = next;
      const double old = bIn[i];
      change = (double(next) - old) * (double(next) - old);
      size = old * old;
    }
  }
  if (sums) {
#pragma unroll
    for (int offset = 8; offset > 0; offset /= 2) {
      change += __shfl_xor_sync(0xFFFFFFFFu, change, offset);
      size += __shfl_xor_sync(0xFFFFFFFFu, size, offset);
    }
    if (lane == 0) {
      atomicAdd(&sums[0], change);
      atomicAdd(&sums[1], size);
    }
  }
}

template <class T>
__global__ void convertMatrix(const float* __restrict__ in, T* __restrict__ out, std::size_t count, float scale) {
  for (std::size_t i = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x; i < count;
       i += std::size_t(gridDim.x) * blockDim.x) {
    if constexpr (sizeof(T) == 2 && std::is_same_v<T, __half>) out[i] = __float2half_rn(in[i] * scale);
    else out[i] = __float2bfloat16_rn(in[i] * scale);
  }
}

/// F (and the vectors) on the device, padded to ld columns.
struct DeviceSystem {
  std::size_t n = 0, ld = 0;
  DeviceBuffer<float> matrixFloat;
  DeviceBuffer<__half> matrixHalf;
  DeviceBuffer<__nv_bfloat16> matrixBf16;
  DeviceBuffer<float> b[2], emission, rho;
  DeviceBuffer<double> sums;
  float matrixScale = 1.0f;  // multiplies the gathered sum: undoes the storage scaling

  Status uploadPlanar(DeviceBuffer<float>& buffer, const float* values) {
    if (Status s = buffer.allocate(3 * ld); !s) return s;
    CUDA_CHECK(cudaMemset(buffer.data(), 0, 3 * ld * sizeof(float)));
    for (int c = 0; c < 3; ++c)
      CUDA_CHECK(cudaMemcpy(buffer.data() + std::size_t(c) * ld, values + std::size_t(c) * n, n * sizeof(float),
                            cudaMemcpyHostToDevice));
    return {};
  }

  Status upload(const float* f, const float* rhoHost, const float* emissionHost, MatrixPrecision precision) {
    if (Status s = matrixFloat.allocate(n * ld); !s) return s;
    CUDA_CHECK(cudaMemset(matrixFloat.data(), 0, n * ld * sizeof(float)));
    CUDA_CHECK(cudaMemcpy2D(matrixFloat.data(), ld * sizeof(float), f, n * sizeof(float), n * sizeof(float), n,
                            cudaMemcpyHostToDevice));
    if (precision != MatrixPrecision::Float) {
      float largest = 0.0f;
      for (std::size_t i = 0; i < n * n; ++i) largest = std::max(largest, std::fabs(f[i]));
      float scale = 1.0f;
      if (precision == MatrixPrecision::Half && largest > 0.0f)
        scale = std::exp2(std::floor(std::log2(16384.0f / largest)));
      matrixScale = 1.0f / scale;
      const int blocks = 132 * 8;
      if (precision == MatrixPrecision::Half) {
        if (Status s = matrixHalf.allocate(n * ld); !s) return s;
        convertMatrix<__half><<<blocks, 256>>>(matrixFloat.data(), matrixHalf.data(), n * ld, scale);
        CUDA_CHECK_LAUNCH(convertMatrix<__half>);
      } else {
        if (Status s = matrixBf16.allocate(n * ld); !s) return s;
        convertMatrix<__nv_bfloat16><<<blocks, 256>>>(matrixFloat.data(), matrixBf16.data(), n * ld, scale);
        CUDA_CHECK_LAUNCH(convertMatrix<__nv_bfloat16>);
      }
      CUDA_CHECK(cudaDeviceSynchronize());
      matrixFloat = DeviceBuffer<float>();  // frees the float copy
    }
    if (Status s = uploadPlanar(emission, emissionHost); !s) return s;
    if (Status s = uploadPlanar(rho, rhoHost); !s) return s;
    if (Status s = uploadPlanar(b[0], emissionHost); !s) return s;  // B_0 = E
    if (Status s = b[1].allocate(3 * ld); !s) return s;
    CUDA_CHECK(cudaMemset(b[1].data(), 0, 3 * ld * sizeof(float)));
    return sums.allocate(2);
  }

  Status launch(MatrixPrecision precision, int from, bool withResidual) {
    const int warps = int((n + kRowsPerWarp - 1) / kRowsPerWarp);
    const int blocks = (warps + kWarpsPerBlock - 1) / kWarpsPerBlock;
    constexpr int threads = kWarpsPerBlock * kWarpSize;
    double* s = withResidual ? sums.data() : nullptr;
    const int to = 1 - from;
    const int rows = int(n);
    switch (precision) {
      case MatrixPrecision::Float:
        jacobiIteration<float><<<blocks, threads>>>(matrixFloat.data(), rows, ld, matrixScale, b[from].data(),
                                                    b[to].data(), emission.data(), rho.data(), s);
        CUDA_CHECK_LAUNCH(jacobiIteration<float>);
        break;
      case MatrixPrecision::Half:
        jacobiIteration<__half><<<blocks, threads>>>(matrixHalf.data(), rows, ld, matrixScale, b[from].data(),
                                                     b[to].data(), emission.data(), rho.data(), s);
        CUDA_CHECK_LAUNCH(jacobiIteration<__half>);
        break;
      case MatrixPrecision::BFloat16:
        jacobiIteration<__nv_bfloat16><<<blocks, threads>>>(matrixBf16.data(), rows, ld, matrixScale,
                                                            b[from].data(), b[to].data(), emission.data(),
                                                            rho.data(), s);
        CUDA_CHECK_LAUNCH(jacobiIteration<__nv_bfloat16>);
        break;
    }
    return {};
  }
};

std::size_t elementBytes(MatrixPrecision p) { return p == MatrixPrecision::Float ? 4 : 2; }

}  // namespace

const char* matrixPrecisionName(MatrixPrecision precision) {
  switch (precision) {
    case MatrixPrecision::Float: return "float";
    case MatrixPrecision::Half: return "half";
    case MatrixPrecision::BFloat16: return "bf16";
  }
  return "?";
}

Result<JacobiResult> solveJacobiOnDevice(const float* f, std::size_t n, const float* rho, const float* emission,
                                         const JacobiOptions& options) {
  if (n == 0) return Error{"solveJacobiOnDevice: empty system"};
  if (n > std::size_t(std::numeric_limits<int>::max() / 2)) return Error{"solveJacobiOnDevice: system too large"};
  if (deviceCount() == 0) return Error{deviceDescription(0)};
  DeviceSystem system;
  system.n = n;
  system.ld = (n + kColumnPadding - 1) / kColumnPadding * kColumnPadding;
  if (Status s = system.upload(f, rho, emission, options.precision); !s) return Error{s.message()};

  cudaEvent_t start = nullptr, stop = nullptr;
  CUDA_CHECK(cudaEventCreate(&start));
  CUDA_CHECK(cudaEventCreate(&stop));
  JacobiResult result;
  result.matrixBytes = double(n) * double(system.ld) * double(elementBytes(options.precision));
  const int every = std::max(1, options.residualEvery);
  int current = 0;
  Status failure;
  CUDA_CHECK(cudaEventRecord(start));
  for (int k = 0;; ++k) {
    const bool check = k % every == 0 || k >= options.maxIterations;
    if (check) {
      if (cudaMemsetAsync(system.sums.data(), 0, 2 * sizeof(double)) != cudaSuccess) {
        failure = Error{"solveJacobiOnDevice: cudaMemsetAsync failed"};
        break;
      }
    }
    if (failure = system.launch(options.precision, current, check); !failure) break;
    if (check) {
      double sums[2] = {0.0, 0.0};
      if (cudaMemcpy(sums, system.sums.data(), sizeof(sums), cudaMemcpyDeviceToHost) != cudaSuccess) {
        failure = Error{"solveJacobiOnDevice: reading the residual failed"};
        break;
      }
      const double size = std::sqrt(sums[1]);
      result.residual = size > 0.0 ? std::sqrt(sums[0]) / size : (sums[0] == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
      result.historyIterations.push_back(k);
      result.history.push_back(result.residual);
      result.iterations = k;
      if (result.residual < options.tolerance || k >= options.maxIterations) {
        result.converged = result.residual < options.tolerance;
        break;  // B_k (in b[current]) is the answer, as on the CPU
      }
    }
    current = 1 - current;
  }
  CUDA_CHECK(cudaEventRecord(stop));
  CUDA_CHECK(cudaEventSynchronize(stop));
  float ms = 0.0f;
  CUDA_CHECK(cudaEventElapsedTime(&ms, start, stop));
  CUDA_CHECK(cudaEventDestroy(start));
  CUDA_CHECK(cudaEventDestroy(stop));
  if (!failure) return Error{failure.message()};
  result.msPerIteration = double(ms) / double(result.iterations + 1);  // the last launch ran too

  result.radiosity.resize(3 * n);
  for (int c = 0; c < 3; ++c)
    CUDA_CHECK(cudaMemcpy(result.radiosity.data() + std::size_t(c) * n,
                          system.b[current].data() + std::size_t(c) * system.ld, n * sizeof(float),
                          cudaMemcpyDeviceToHost));
  return result;
}

}  // namespace penumbra::cuda
