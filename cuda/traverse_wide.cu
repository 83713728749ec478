// The wide-layout traversal kernels: cuda/bvh_wide_traverse.h does the work
// per ray; this file schedules rays onto threads (as traverse.cu does for the
// binary layout, with the same persistent-thread loop) and moves data.
#include "cuda/traverse_wide.h"

#include <algorithm>
#include <limits>

#include "cuda/check.h"
#include "cuda/device.h"
#include "cuda/device_buffer.h"
#include "cuda/trace_kernels.cuh"

namespace penumbra::cuda {

namespace {

using kernels::kThreadsPerBlock;
using kernels::kWarpSize;

template <bool AnyHit>
__device__ inline void traceOneWide(const GpuWideNode* nodes, const GpuTriangle* triangles, const Ray* rays, int i,
                                    GpuHit* hits, std::uint8_t* occluded) {
  GpuHit hit;
  const bool found = traverseWideBvh<AnyHit>(nodes, triangles, kernels::loadRay(rays, i), hit);
  if constexpr (AnyHit) {
    occluded[i] = found ? 1 : 0;
  } else {
    float4 out;
    out.x = hit.t;
    out.y = __uint_as_float(hit.triangle);
    out.z = hit.u;
    out.w = hit.v;
    reinterpret_cast<float4*>(hits)[i] = out;
  }
}

template <bool AnyHit>
__global__ void __launch_bounds__(kThreadsPerBlock) wideTraceKernel(const GpuWideNode* nodes,
                                                                   const GpuTriangle* triangles, const Ray* rays,
                                                                   int count, GpuHit* hits, std::uint8_t* occluded) {
  const int i = int(blockIdx.x * blockDim.x + threadIdx.x);
  if (i < count) traceOneWide<AnyHit>(nodes, triangles, rays, i, hits, occluded);
}

template <bool AnyHit>
__global__ void __launch_bounds__(kThreadsPerBlock) persistentWideTraceKernel(const GpuWideNode* nodes,
                                                                             const GpuTriangle* triangles,
                                                                             const Ray* rays, int count, GpuHit* hits,
                                                                             std::uint8_t* occluded, int* nextRay) {
  const int lane = int(threadIdx.x) & (kWarpSize - 1);
  for (;;) {
    int base = 0;
    if (lane == 0) base = atomicAdd(nextRay, kWarpSize);
    base = __shfl_sync(0xFFFFFFFFu, base, 0);
    if (base >= count) return;
    const int i = base + lane;
    if (i < count) traceOneWide<AnyHit>(nodes, triangles, rays, i, hits, occluded);
  }
}

/// What one launch needs resident on the device.
struct WideBatch {
  DeviceBuffer<GpuWideNode> nodes;
  DeviceBuffer<GpuTriangle> triangles;
  DeviceBuffer<Ray> rays;
  DeviceBuffer<GpuHit> hits;
  DeviceBuffer<std::uint8_t> occluded;
  DeviceBuffer<int> counter;
  int persistentBlocks = 0;

  Status prepare(const GpuWideBvh& bvh, const std::vector<Ray>& hostRays, TraceQuery query) {
    if (Status s = nodes.upload(bvh.nodes); !s) return s;
    if (Status s = triangles.upload(bvh.triangles); !s) return s;
    if (Status s = rays.upload(hostRays); !s) return s;
    if (query == TraceQuery::Closest) {
      if (Status s = hits.allocate(hostRays.size()); !s) return s;
    } else if (Status s = occluded.allocate(hostRays.size()); !s) {
      return s;
    }
    if (Status s = counter.allocate(1); !s) return s;
    int device = 0, sms = 0, perSm = 0;
    CUDA_CHECK(cudaGetDevice(&device));
    CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
    if (query == TraceQuery::Closest)
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, persistentWideTraceKernel<false>, kThreadsPerBlock, 0));
    else
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, persistentWideTraceKernel<true>, kThreadsPerBlock, 0));
    persistentBlocks = std::max(1, sms * perSm);
    return {};
  }

  /// Queues one launch on the default stream.
  Status launch(TraceQuery query, TraceScheduling scheduling) {
    const int count = int(rays.size());
    if (count == 0) return {};
    if (scheduling == TraceScheduling::PersistentWithContraction)
      return Error{"the wide-layout kernels are built without FMA contraction only"};
    if (scheduling == TraceScheduling::OneRayPerThread) {
      const int blocks = (count + kThreadsPerBlock - 1) / kThreadsPerBlock;
      if (query == TraceQuery::Closest) {
        wideTraceKernel<false><<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count,
                                                             hits.data(), nullptr);
        CUDA_CHECK_LAUNCH(wideTraceKernel<false>);
      } else {
        wideTraceKernel<true><<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count,
                                                            nullptr, occluded.data());
        CUDA_CHECK_LAUNCH(wideTraceKernel<true>);
      }
      return {};
    }
    CUDA_CHECK(cudaMemsetAsync(counter.data(), 0, sizeof(int)));
    const int blocks = std::min(persistentBlocks, (count + kThreadsPerBlock - 1) / kThreadsPerBlock);
    if (query == TraceQuery::Closest) {
      persistentWideTraceKernel<false><<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(),
                                                                     count, hits.data(), nullptr, counter.data());
      CUDA_CHECK_LAUNCH(persistentWideTraceKernel<false>);
    } else {
      persistentWideTraceKernel<true><<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(),
                                                                    count, nullptr, occluded.data(), counter.data());
      CUDA_CHECK_LAUNCH(persistentWideTraceKernel<true>);
    }
    return {};
  }
};

Status checkInputs(const std::vector<Ray>& rays) {
  if (rays.size() > std::size_t(std::numeric_limits<int>::max() - 2 * kWarpSize))
    return Error{"trace: at most 2^31 - 65 rays in one batch"};
  if (deviceCount() == 0) return Error{deviceDescription(0)};
  return {};
}

/// Poisons the output so that an element the kernel failed to write shows.
template <class T>
Status poison(DeviceBuffer<T>& buffer) {
  if (buffer.size() == 0) return {};
  CUDA_CHECK(cudaMemset(buffer.data(), 0xCD, buffer.size() * sizeof(T)));
  return {};
}

}  // namespace

Result<std::vector<GpuHit>> traceClosestWide(const GpuWideBvh& bvh, const std::vector<Ray>& rays,
                                             TraceScheduling scheduling) {
  if (rays.empty()) return std::vector<GpuHit>{};
  if (Status s = checkInputs(rays); !s) return Error{s.message()};
  WideBatch batch;
  if (Status s = batch.prepare(bvh, rays, TraceQuery::Closest); !s) return Error{s.message()};
  if (Status s = poison(batch.hits); !s) return Error{s.message()};
  if (Status s = batch.launch(TraceQuery::Closest, scheduling); !s) return Error{s.message()};
  std::vector<GpuHit> hits;
  if (Status s = batch.hits.download(hits); !s) return Error{s.message()};
  return hits;
}

Result<std::vector<std::uint8_t>> traceAnyWide(const GpuWideBvh& bvh, const std::vector<Ray>& rays,
                                               TraceScheduling scheduling) {
  if (rays.empty()) return std::vector<std::uint8_t>{};
  if (Status s = checkInputs(rays); !s) return Error{s.message()};
  WideBatch batch;
  if (Status s = batch.prepare(bvh, rays, TraceQuery::Any); !s) return Error{s.message()};
  if (Status s = poison(batch.occluded); !s) return Error{s.message()};
  if (Status s = batch.launch(TraceQuery::Any, scheduling); !s) return Error{s.message()};
  std::vector<std::uint8_t> occluded;
  if (Status s = batch.occluded.download(occluded); !s) return Error{s.message()};
  return occluded;
}

Result<TraceTiming> timeTraceWide(const GpuWideBvh& bvh, const std::vector<Ray>& rays, TraceQuery query,
                                  const TraceBenchOptions& options) {
  if (rays.empty()) return Error{"timeTraceWide: no rays"};
  if (Status s = checkInputs(rays); !s) return Error{s.message()};
  WideBatch batch;
  if (Status s = batch.prepare(bvh, rays, query); !s) return Error{s.message()};
  for (int i = 0; i < options.warmup; ++i)
    if (Status s = batch.launch(query, options.scheduling); !s) return Error{s.message()};
  cudaEvent_t start = nullptr, stop = nullptr;
  if (cudaEventCreate(&start) != cudaSuccess || cudaEventCreate(&stop) != cudaSuccess)
    return Error{"timeTraceWide: cudaEventCreate failed"};
  std::vector<float> ms;
  Status failure;
  for (int i = 0; i < std::max(1, options.repeats) && failure; ++i) {
    cudaEventRecord(start);
    failure = batch.launch(query, options.scheduling);
    cudaEventRecord(stop);
    float elapsed = 0.0f;
    if (cudaEventSynchronize(stop) != cudaSuccess || cudaEventElapsedTime(&elapsed, start, stop) != cudaSuccess)
      failure = Error{"timeTraceWide: event timing failed"};
    ms.push_back(elapsed);
  }
  cudaEventDestroy(start);
  cudaEventDestroy(stop);
  if (!failure) return Error{failure.message()};
  std::sort(ms.begin(), ms.end());
  TraceTiming timing;
  timing.repeats = int(ms.size());
  timing.medianMs = ms[ms.size() / 2];
  timing.minMs = ms.front();
  timing.maxMs = ms.back();
  timing.rays = rays.size();
  return timing;
}

}  // namespace penumbra::cuda
