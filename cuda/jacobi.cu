#include "cuda/jacobi.h"

#include <cuda_bf16.h>
#include <cuda_fp16.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>

#include "cuda/check.h"
#include "cuda/device.h"
#include "cuda/device_buffer.h"
#include "cuda/nccl_loader.h"

namespace penumbra::cuda {

namespace {

constexpr int kRowsPerWarp = 4;
constexpr int kWarpsPerBlock = 8;
constexpr int kWarpSize = 32;
/// Rows are padded to a multiple of this many columns (zeros in F and B), so
/// every lane's 16-byte load is in bounds and aligned, with no tail loop.
constexpr std::size_t kColumnPadding = 256;

__device__ inline float2 toFloat2(__half2 pair) { return __half22float2(pair); }
__device__ inline float2 toFloat2(__nv_bfloat162 pair) { return __bfloat1622float2(pair); }

/// 16 bytes of one row of F as floats: eight half or bf16 values, converted in pairs.
template <class T>
struct Slice {
  static constexpr int kCount = 8;
  using Pair = std::conditional_t<std::is_same_v<T, __half>, __half2, __nv_bfloat162>;
  __device__ static void load(const T* p, float (&out)[kCount]) {
    const uint4 v = __ldcs(reinterpret_cast<const uint4*>(p));
    const unsigned words[4] = {v.x, v.y, v.z, v.w};
#pragma unroll
    for (int k = 0; k < 4; ++k) {
      Pair h;
      memcpy(&h, &words[k], sizeof(h));
      const float2 f = toFloat2(h);
      out[2 * k] = f.x;
      out[2 * k + 1] = f.y;
    }
  }
};

template <>
struct Slice<float> {
  static constexpr int kCount = 4;
  __device__ static void load(const float* p, float (&out)[kCount]) {
    const float4 v = __ldcs(reinterpret_cast<const float4*>(p));  // streamed: F is read once per iteration
    out[0] = v.x; out[1] = v.y; out[2] = v.z; out[3] = v.w;
  }
};

/// One Jacobi iteration for kRowsPerWarp rows per warp, over the rows
/// [rowBegin, rowEnd) of the system; f holds those rows only (row r at
/// (r - rowBegin) * ld). b, emission and rho are whole and channel-planar with
/// stride ld. sums (when not null) receives ||bOut - bIn||^2 and ||bIn||^2
/// over the rows of this launch.
template <class T>
__global__ void __launch_bounds__(kWarpsPerBlock* kWarpSize)
    jacobiIteration(const T* __restrict__ f, int rowBegin, int rowEnd, std::size_t ld, float matrixScale,
                    const float* __restrict__ bIn, float* __restrict__ bOut, const float* __restrict__ emission,
                    const float* __restrict__ rho, double* sums) {
  constexpr int kVec = Slice<T>::kCount;
  const int lane = int(threadIdx.x) & (kWarpSize - 1);
  const int warp = int(blockIdx.x) * kWarpsPerBlock + int(threadIdx.x) / kWarpSize;
  const int row0 = rowBegin + warp * kRowsPerWarp;
  if (row0 >= rowEnd) return;

  float sum[kRowsPerWarp][3] = {};
  const T* rows[kRowsPerWarp];
#pragma unroll
  for (int r = 0; r < kRowsPerWarp; ++r)  // clamped rows are discarded
    rows[r] = f + std::size_t(min(row0 + r, rowEnd - 1) - rowBegin) * ld;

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
    if (row < rowEnd) {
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

constexpr int kConvertThreads = 256;

/// The blocks of `threads` threads of `kernel` that `device` holds at once: a
/// grid-stride loop's grid that fills the GPU, whatever its multiprocessors.
template <class Kernel>
Status fillingGrid(Kernel kernel, int threads, int device, int& blocks) {
  int multiprocessors = 0, perMultiprocessor = 0;
  CUDA_CHECK(cudaDeviceGetAttribute(&multiprocessors, cudaDevAttrMultiProcessorCount, device));
  CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perMultiprocessor, kernel, threads, 0));
  blocks = std::max(1, multiprocessors * perMultiprocessor);
  return {};
}

/// One GPU's share of the system: its block of rows of F and the whole of B,
/// E and rho, padded to ld columns, with its own stream.
struct Slot {
  int device = 0;
  int rowBegin = 0, rowEnd = 0;
  cudaStream_t stream = nullptr;
  DeviceEvent computed;  // recorded after this slot's kernel of the current iteration
  DeviceBuffer<float> matrixFloat;
  DeviceBuffer<__half> matrixHalf;
  DeviceBuffer<__nv_bfloat16> matrixBf16;
  DeviceBuffer<float> b[2], emission, rho;
  DeviceBuffer<double> sums;

  Slot() = default;
  Slot(const Slot&) = delete;
  Slot& operator=(const Slot&) = delete;
  ~Slot() {
    // The buffers and the event (released after this body) and the stream belong to `device`.
    CUDA_CHECK_LOG(cudaSetDevice(device));
    if (stream) CUDA_CHECK_LOG(cudaStreamDestroy(stream));
  }
  std::size_t rows() const { return std::size_t(rowEnd - rowBegin); }
};

struct System {
  std::size_t n = 0, ld = 0;
  int blockRows = 0;         // rows per slot (the last may hold fewer); the all-gather's count
  float matrixScale = 1.0f;  // multiplies the gathered sum: undoes the storage scaling
  MatrixPrecision precision = MatrixPrecision::Float;
  std::vector<std::unique_ptr<Slot>> slots;
  const NcclApi* nccl = nullptr;
  std::vector<NcclApi::Comm> comms;
  std::string exchange;

  System() = default;
  System(const System&) = delete;
  System& operator=(const System&) = delete;
  ~System() {
    for (NcclApi::Comm comm : comms)
      if (comm) nccl->commDestroy(comm);
  }

  Status uploadPlanar(DeviceBuffer<float>& buffer, const float* values) {
    if (Status s = buffer.allocate(3 * ld); !s) return s;
    CUDA_CHECK(cudaMemset(buffer.data(), 0, 3 * ld * sizeof(float)));
    if (!values) return {};
    for (int c = 0; c < 3; ++c)
      CUDA_CHECK(cudaMemcpy(buffer.data() + std::size_t(c) * ld, values + std::size_t(c) * n, n * sizeof(float),
                            cudaMemcpyHostToDevice));
    return {};
  }

  Status upload(Slot& slot, const float* f, const float* rhoHost, const float* emissionHost, float scale) {
    CUDA_CHECK(cudaSetDevice(slot.device));
    CUDA_CHECK(cudaStreamCreate(&slot.stream));
    if (Status s = slot.computed.create(cudaEventDisableTiming); !s) return s;
    const std::size_t rows = slot.rows();
    if (rows > 0) {
      if (Status s = slot.matrixFloat.allocate(rows * ld); !s) return s;
      CUDA_CHECK(cudaMemset(slot.matrixFloat.data(), 0, rows * ld * sizeof(float)));
      CUDA_CHECK(cudaMemcpy2D(slot.matrixFloat.data(), ld * sizeof(float), f + std::size_t(slot.rowBegin) * n,
                              n * sizeof(float), n * sizeof(float), rows, cudaMemcpyHostToDevice));
      if (precision != MatrixPrecision::Float) {
        int blocks = 0;
        if (precision == MatrixPrecision::Half) {
          if (Status s = slot.matrixHalf.allocate(rows * ld); !s) return s;
          if (Status s = fillingGrid(convertMatrix<__half>, kConvertThreads, slot.device, blocks); !s) return s;
          convertMatrix<__half><<<blocks, kConvertThreads>>>(slot.matrixFloat.data(), slot.matrixHalf.data(),
                                                             rows * ld, scale);
          CUDA_CHECK_LAUNCH(convertMatrix<__half>);
        } else {
          if (Status s = slot.matrixBf16.allocate(rows * ld); !s) return s;
          if (Status s = fillingGrid(convertMatrix<__nv_bfloat16>, kConvertThreads, slot.device, blocks); !s) return s;
          convertMatrix<__nv_bfloat16><<<blocks, kConvertThreads>>>(slot.matrixFloat.data(), slot.matrixBf16.data(),
                                                                    rows * ld, scale);
          CUDA_CHECK_LAUNCH(convertMatrix<__nv_bfloat16>);
        }
        CUDA_CHECK(cudaDeviceSynchronize());
        slot.matrixFloat = DeviceBuffer<float>();  // frees the float copy
      }
    }
    if (Status s = uploadPlanar(slot.emission, emissionHost); !s) return s;
    if (Status s = uploadPlanar(slot.rho, rhoHost); !s) return s;
    if (Status s = uploadPlanar(slot.b[0], emissionHost); !s) return s;  // B_0 = E
    if (Status s = uploadPlanar(slot.b[1], nullptr); !s) return s;     // padding stays 0: 0 * NaN would spread
    return slot.sums.allocate(2);
  }

  template <class T>
  Status launchIteration(Slot& slot, const T* matrix, int blocks, const float* bIn, float* bOut, double* sums) {
    jacobiIteration<T><<<blocks, kWarpsPerBlock * kWarpSize, 0, slot.stream>>>(
        matrix, slot.rowBegin, slot.rowEnd, ld, matrixScale, bIn, bOut, slot.emission.data(), slot.rho.data(), sums);
    CUDA_CHECK_LAUNCH(jacobiIteration<T>);
    return {};
  }

  /// Queues one iteration's kernel on the slot's stream.
  Status launch(Slot& slot, int from, bool withResidual) {
    CUDA_CHECK(cudaSetDevice(slot.device));
    if (withResidual) CUDA_CHECK(cudaMemsetAsync(slot.sums.data(), 0, 2 * sizeof(double), slot.stream));
    if (slot.rows() > 0) {
      const int warps = int((slot.rows() + kRowsPerWarp - 1) / kRowsPerWarp);
      const int blocks = (warps + kWarpsPerBlock - 1) / kWarpsPerBlock;
      double* s = withResidual ? slot.sums.data() : nullptr;
      const int to = 1 - from;
      const float* bIn = slot.b[from].data();
      float* bOut = slot.b[to].data();
      Status launched;
      switch (precision) {
        case MatrixPrecision::Float:
          launched = launchIteration(slot, slot.matrixFloat.data(), blocks, bIn, bOut, s);
          break;
        case MatrixPrecision::Half:
          launched = launchIteration(slot, slot.matrixHalf.data(), blocks, bIn, bOut, s);
          break;
        case MatrixPrecision::BFloat16:
          launched = launchIteration(slot, slot.matrixBf16.data(), blocks, bIn, bOut, s);
          break;
      }
      if (!launched) return launched;
    }
    CUDA_CHECK(cudaEventRecord(slot.computed.get(), slot.stream));
    return {};
  }

  /// Chooses how blocks travel; NCCL needs distinct devices (one rank per GPU).
  Status prepareExchange(bool disableNccl) {
    if (slots.size() == 1) {
      exchange = "none";
      return {};
    }
    bool distinct = true, peer = true;
    for (std::size_t a = 0; a < slots.size(); ++a)
      for (std::size_t b = 0; b < slots.size(); ++b) {
        if (a == b) continue;
        const int da = slots[a]->device, db = slots[b]->device;
        if (da == db) {
          distinct = false;
          continue;
        }
        int can = 0;
        CUDA_CHECK(cudaDeviceCanAccessPeer(&can, da, db));
        if (!can) {
          peer = false;
          continue;
        }
        CUDA_CHECK(cudaSetDevice(da));
        const cudaError_t enabled = cudaDeviceEnablePeerAccess(db, 0);
        if (enabled == cudaErrorPeerAccessAlreadyEnabled) (void)cudaGetLastError();
        else CUDA_CHECK(enabled);
      }
    if (!distinct) {
      exchange = "copies on one device (virtual GPUs)";
      return {};
    }
    std::string why = "disabled";
    if (!disableNccl) {
      nccl = loadNccl(why);
      if (nccl) {
        std::vector<int> devices;
        for (const auto& slot : slots) devices.push_back(slot->device);
        comms.assign(slots.size(), nullptr);
        const int result = nccl->commInitAll(comms.data(), int(slots.size()), devices.data());
        if (result == 0) {
          exchange = "nccl all-gather (NCCL " + std::to_string(nccl->version) + ")";
          return {};
        }
        why = std::string("ncclCommInitAll failed: ") + nccl->errorString(result);
        comms.clear();
        nccl = nullptr;
      }
    }
    exchange = std::string(peer ? "peer copies (P2P)" : "peer copies (through the host)") + "; NCCL not used: " + why;
    return {};
  }

  /// Every slot's block of B_{k+1} (in b[to]) to every other slot.
  Status exchangeBlocks(int to) {
    if (slots.size() == 1) return {};
    if (nccl) {
      if (int r = nccl->groupStart(); r != 0) return Error{std::string("ncclGroupStart: ") + nccl->errorString(r)};
      for (int c = 0; c < 3; ++c)
        for (std::size_t g = 0; g < slots.size(); ++g) {
          float* whole = slots[g]->b[to].data() + std::size_t(c) * ld;
          // In place: rank g's block already sits at its offset in the receive buffer.
          const int r = nccl->allGatherFloat(whole + std::size_t(g) * std::size_t(blockRows), whole,
                                             std::size_t(blockRows), comms[g], slots[g]->stream);
          if (r != 0) {
            nccl->groupEnd();
            return Error{std::string("ncclAllGather: ") + nccl->errorString(r)};
          }
        }
      if (int r = nccl->groupEnd(); r != 0) return Error{std::string("ncclGroupEnd: ") + nccl->errorString(r)};
      return {};
    }
    for (const auto& target : slots) {
      CUDA_CHECK(cudaSetDevice(target->device));
      for (const auto& source : slots) {
        if (source == target || source->rows() == 0) continue;
        CUDA_CHECK(cudaStreamWaitEvent(target->stream, source->computed.get(), 0));
        for (int c = 0; c < 3; ++c) {
          const std::size_t at = std::size_t(c) * ld + std::size_t(source->rowBegin);
          CUDA_CHECK(cudaMemcpyPeerAsync(target->b[to].data() + at, target->device, source->b[to].data() + at,
                                         source->device, source->rows() * sizeof(float), target->stream));
        }
      }
    }
    return {};
  }

  /// ||B_{k+1} - B_k||^2 and ||B_k||^2 summed over the slots (waits for them).
  Status readSums(double& change, double& size) {
    change = size = 0.0;
    for (const auto& slot : slots) {
      double host[2] = {0.0, 0.0};
      CUDA_CHECK(cudaSetDevice(slot->device));
      CUDA_CHECK(cudaMemcpyAsync(host, slot->sums.data(), sizeof(host), cudaMemcpyDeviceToHost, slot->stream));
      CUDA_CHECK(cudaStreamSynchronize(slot->stream));
      change += host[0];
      size += host[1];
    }
    return {};
  }
};

std::size_t elementBytes(MatrixPrecision p) { return p == MatrixPrecision::Float ? 4 : 2; }

/// The power of two half storage multiplies F by (see MatrixPrecision).
float storageScale(const float* f, std::size_t n, MatrixPrecision precision) {
  if (precision != MatrixPrecision::Half) return 1.0f;
  float largest = 0.0f;
  for (std::size_t i = 0; i < n * n; ++i) largest = std::max(largest, std::fabs(f[i]));
  return largest > 0.0f ? std::exp2(std::floor(std::log2(16384.0f / largest))) : 1.0f;
}

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The iterations, back to back; B_k of the last one in `current` on every slot.
Status iterate(System& system, const JacobiOptions& options, JacobiResult& result, int& current) {
  const int every = std::max(1, options.residualEvery);
  const auto clock = std::chrono::steady_clock::now();
  for (int k = 0;; ++k) {
    const bool check = k % every == 0 || k >= options.maxIterations;
    for (const auto& slot : system.slots)
      if (Status s = system.launch(*slot, current, check); !s) return s;
    if (check) {
      double change = 0.0, size = 0.0;
      if (Status s = system.readSums(change, size); !s) return s;
      const double norm = std::sqrt(size);
      result.residual = norm > 0.0 ? std::sqrt(change) / norm
                                   : (change == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
      result.historyIterations.push_back(k);
      result.history.push_back(result.residual);
      result.historySeconds.push_back(since(clock));
      result.iterations = k;
      if (options.onResidual) options.onResidual(k, result.residual);
      if (result.residual < options.tolerance || k >= options.maxIterations) {
        result.converged = result.residual < options.tolerance;
        return {};  // B_k (in b[current]) is the answer, as on the CPU
      }
    }
    if (Status s = system.exchangeBlocks(1 - current); !s) return s;
    current = 1 - current;
  }
}

}  // namespace

Result<JacobiResult> solveJacobiOnDevice(const float* f, std::size_t n, const float* rho, const float* emission,
                                         const JacobiOptions& options) {
  if (n == 0) return Error{"solveJacobiOnDevice: empty system"};
  if (n > std::size_t(std::numeric_limits<int>::max() / 2)) return Error{"solveJacobiOnDevice: system too large"};
  Result<std::vector<int>> devices = selectDevices(options.gpus, options.forceVirtualGpus);
  if (!devices) return devices.error();
  const std::size_t gpus = devices->size();

  System system;
  system.n = n;
  system.precision = options.precision;
  // Blocks of a multiple of the rows a warp computes, so no warp straddles two GPUs.
  system.blockRows = int((n + gpus - 1) / gpus + kRowsPerWarp - 1) / kRowsPerWarp * kRowsPerWarp;
  const std::size_t covered = std::max(n, gpus * std::size_t(system.blockRows));
  system.ld = (covered + kColumnPadding - 1) / kColumnPadding * kColumnPadding;
  const float scale = storageScale(f, n, options.precision);
  system.matrixScale = 1.0f / scale;
  for (std::size_t g = 0; g < gpus; ++g) {
    auto slot = std::make_unique<Slot>();
    slot->device = devices.value()[g];
    slot->rowBegin = int(std::min(n, g * std::size_t(system.blockRows)));
    slot->rowEnd = int(std::min(n, (g + 1) * std::size_t(system.blockRows)));
    system.slots.push_back(std::move(slot));
    if (Status s = system.upload(*system.slots.back(), f, rho, emission, scale); !s) return s.error();
  }
  if (Status s = system.prepareExchange(options.disableNccl); !s) return s.error();

  JacobiResult result;
  result.devices = devices.value();
  result.exchange = system.exchange;
  result.matrixBytes = double(n) * double(system.ld) * double(elementBytes(options.precision));

  // Timed on the first slot's device: the other streams start after its start
  // event and it waits for theirs before its stop event.
  Slot& first = *system.slots.front();
  CUDA_CHECK(cudaSetDevice(first.device));
  DeviceEvent start, stop;
  if (Status s = start.create(); !s) return s.error();
  if (Status s = stop.create(); !s) return s.error();
  CUDA_CHECK(cudaEventRecord(start.get(), first.stream));
  for (const auto& slot : system.slots) {
    CUDA_CHECK(cudaSetDevice(slot->device));
    CUDA_CHECK(cudaStreamWaitEvent(slot->stream, start.get(), 0));
  }
  int current = 0;
  const Status failure = iterate(system, options, result, current);
  CUDA_CHECK(cudaSetDevice(first.device));
  for (const auto& slot : system.slots) CUDA_CHECK(cudaStreamWaitEvent(first.stream, slot->computed.get(), 0));
  CUDA_CHECK(cudaEventRecord(stop.get(), first.stream));
  CUDA_CHECK(cudaEventSynchronize(stop.get()));
  float ms = 0.0f;
  CUDA_CHECK(cudaEventElapsedTime(&ms, start.get(), stop.get()));
  if (!failure) return failure.error();
  result.msPerIteration = double(ms) / double(result.iterations + 1);  // the last launch ran too

  result.radiosity.resize(3 * n);
  for (int c = 0; c < 3; ++c)
    CUDA_CHECK(cudaMemcpy(result.radiosity.data() + std::size_t(c) * n,
                          first.b[current].data() + std::size_t(c) * system.ld, n * sizeof(float),
                          cudaMemcpyDeviceToHost));
  return result;
}

}  // namespace penumbra::cuda
