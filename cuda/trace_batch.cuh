#pragma once
// One batch of rays resident on the device for the kernels of
// cuda/trace_kernels.cuh: upload, launch by TraceScheduling, answers back,
// and the timed launches, for traverse.cu. Device code: include from .cu
// files only.
#include <algorithm>
#include <limits>
#include <vector>

#include "cuda/check.h"
#include "cuda/device.h"
#include "cuda/device_buffer.h"
#include "cuda/trace_kernels.cuh"
#include "cuda/traverse.h"

namespace penumbra::cuda::kernels {
namespace {

constexpr int kHighOccupancyBlocks = 10;  // per multiprocessor: see persistentTraceKernel

struct TraceBatch {
  DeviceBuffer<GpuBvhNode> nodes;
  DeviceBuffer<GpuTriangle> triangles;
  DeviceBuffer<Ray> rays;
  DeviceBuffer<GpuHit> hits;
  DeviceBuffer<std::uint8_t> occluded;
  DeviceBuffer<int> counter;
  int persistentBlocks = 0;
  int highOccupancyBlocks = 0;

  Status prepare(const GpuBvh& bvh, const std::vector<Ray>& hostRays, TraceQuery query) {
    if (Status s = nodes.upload(bvh.nodes); !s) return s;
    if (Status s = triangles.upload(bvh.triangles); !s) return s;
    if (Status s = rays.upload(hostRays); !s) return s;
    if (query == TraceQuery::Closest) {
      if (Status s = hits.allocate(hostRays.size()); !s) return s;
    } else if (Status s = occluded.allocate(hostRays.size()); !s) {
      return s;
    }
    if (Status s = counter.allocate(1); !s) return s;
    int device = 0, sms = 0, perSm = 0, cappedPerSm = 0;
    CUDA_CHECK(cudaGetDevice(&device));
    CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
    if (query == TraceQuery::Closest) {
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, persistentTraceKernel<false>,
                                                               kThreadsPerBlock, 0));
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
          &cappedPerSm, persistentTraceKernel<false, false, kHighOccupancyBlocks>, kThreadsPerBlock, 0));
    } else {
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, persistentTraceKernel<true>,
                                                               kThreadsPerBlock, 0));
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
          &cappedPerSm, persistentTraceKernel<true, false, kHighOccupancyBlocks>, kThreadsPerBlock, 0));
    }
    persistentBlocks = std::max(1, sms * perSm);
    highOccupancyBlocks = std::max(1, sms * cappedPerSm);
    return {};
  }

  /// Queues one launch on the default stream.
  Status launch(TraceQuery query, TraceScheduling scheduling) {
    const int count = int(rays.size());
    if (count == 0) return {};
    const bool any = query == TraceQuery::Any;
    GpuHit* const closestOut = any ? nullptr : hits.data();
    std::uint8_t* const anyOut = any ? occluded.data() : nullptr;
    const int gridBlocks = (count + kThreadsPerBlock - 1) / kThreadsPerBlock;
    if (scheduling == TraceScheduling::OneRayPerThread) {
      if (any) traceKernel<true><<<gridBlocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count, closestOut, anyOut);
      else traceKernel<false><<<gridBlocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count, closestOut, anyOut);
      CUDA_CHECK_LAUNCH(traceKernel);
      return {};
    }
    CUDA_CHECK(cudaMemsetAsync(counter.data(), 0, sizeof(int)));
    const int blocks = std::min(scheduling == TraceScheduling::PersistentHighOccupancy ? highOccupancyBlocks
                                                                                       : persistentBlocks,
                                gridBlocks);
    const auto args = [&](auto kernel) {
      kernel<<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count, closestOut, anyOut,
                                           counter.data());
    };
    switch (scheduling) {
      case TraceScheduling::PersistentSpeculative:
        if (any) args(persistentTraceKernel<true, true>);
        else args(persistentTraceKernel<false>);
        break;
      case TraceScheduling::PersistentHighOccupancy:
        if (any) args(persistentTraceKernel<true, false, kHighOccupancyBlocks>);
        else args(persistentTraceKernel<false, false, kHighOccupancyBlocks>);
        break;
      default:
        if (any) args(persistentTraceKernel<true>);
        else args(persistentTraceKernel<false>);
        break;
    }
    CUDA_CHECK_LAUNCH(persistentTraceKernel);
    return {};
  }
};

inline Status checkTraceInputs(const std::vector<Ray>& rays) {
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

/// Closest hits (AnyHit false, as GpuHit) or occlusion (as uint8) of `rays` through `bvh`.
template <bool AnyHit>
auto traceWith(const GpuBvh& bvh, const std::vector<Ray>& rays, TraceScheduling scheduling)
    -> Result<std::vector<std::conditional_t<AnyHit, std::uint8_t, GpuHit>>> {
  using Answer = std::conditional_t<AnyHit, std::uint8_t, GpuHit>;
  constexpr TraceQuery query = AnyHit ? TraceQuery::Any : TraceQuery::Closest;
  if (rays.empty()) return std::vector<Answer>{};
  if (Status s = checkTraceInputs(rays); !s) return Error{s.message()};
  TraceBatch batch;
  if (Status s = batch.prepare(bvh, rays, query); !s) return Error{s.message()};
  DeviceBuffer<Answer>& out = [&]() -> DeviceBuffer<Answer>& {
    if constexpr (AnyHit) return batch.occluded;
    else return batch.hits;
  }();
  if (Status s = poison(out); !s) return Error{s.message()};
  if (Status s = batch.launch(query, scheduling); !s) return Error{s.message()};
  std::vector<Answer> answers;
  if (Status s = out.download(answers); !s) return Error{s.message()};
  return answers;
}

/// The kernel alone (no transfers): warm-up launches, then the median of `repeats`, by CUDA events.
inline Result<TraceTiming> timeTraceWith(const GpuBvh& bvh, const std::vector<Ray>& rays, TraceQuery query,
                                         const TraceBenchOptions& options) {
  if (rays.empty()) return Error{"timeTrace: no rays"};
  if (Status s = checkTraceInputs(rays); !s) return Error{s.message()};
  TraceBatch batch;
  if (Status s = batch.prepare(bvh, rays, query); !s) return Error{s.message()};
  for (int i = 0; i < options.warmup; ++i)
    if (Status s = batch.launch(query, options.scheduling); !s) return Error{s.message()};
  DeviceEvent start, stop;
  if (!start.create() || !stop.create()) return Error{"timeTrace: cudaEventCreate failed"};
  std::vector<float> ms;
  Status failure;
  for (int i = 0; i < std::max(1, options.repeats) && failure; ++i) {
    cudaEventRecord(start.get());
    failure = batch.launch(query, options.scheduling);
    cudaEventRecord(stop.get());
    float elapsed = 0.0f;
    if (cudaEventSynchronize(stop.get()) != cudaSuccess ||
        cudaEventElapsedTime(&elapsed, start.get(), stop.get()) != cudaSuccess)
      failure = Error{"timeTrace: event timing failed"};
    ms.push_back(elapsed);
  }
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

}  // namespace
}  // namespace penumbra::cuda::kernels
