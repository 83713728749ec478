// The traversal kernels: cuda/bvh_traverse.h does the work per ray; this file
// only schedules rays onto threads and moves data.
#include "cuda/traverse.h"

#include <algorithm>
#include <limits>

#include "cuda/check.h"
#include "cuda/device.h"
#include "cuda/device_buffer.h"
#include "cuda/trace_kernels.cuh"
#include "cuda/traverse_contracted.h"

namespace penumbra::cuda {

namespace {

using kernels::kThreadsPerBlock;
using kernels::kWarpSize;
using kernels::persistentTraceKernel;
using kernels::traceKernel;

constexpr int kHighOccupancyBlocks = 10;  // 10 x 128 threads: 62.5% of an H100 multiprocessor, at most 48 registers
constexpr auto kHighOccupancyClosest = persistentTraceKernel<false, false, kHighOccupancyBlocks>;
constexpr auto kHighOccupancyAny = persistentTraceKernel<true, true, kHighOccupancyBlocks>;

/// What one launch needs resident on the device.
struct DeviceBatch {
  DeviceBuffer<GpuBvhNode> nodes;
  DeviceBuffer<GpuTriangle> triangles;
  DeviceBuffer<Ray> rays;
  DeviceBuffer<GpuHit> hits;
  DeviceBuffer<std::uint8_t> occluded;
  DeviceBuffer<int> counter;
  int persistentBlocks = 0;
  int highOccupancyBlocks = 0;  // for the kernels capped at kHighOccupancyBlocks per multiprocessor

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
    int device = 0, sms = 0, perSm = 0;
    CUDA_CHECK(cudaGetDevice(&device));
    CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
    if (query == TraceQuery::Closest)
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, persistentTraceKernel<false>, kThreadsPerBlock, 0));
    else
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, persistentTraceKernel<true>, kThreadsPerBlock, 0));
    persistentBlocks = std::max(1, sms * perSm);
    if (query == TraceQuery::Closest)
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, kHighOccupancyClosest, kThreadsPerBlock, 0));
    else
      CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, kHighOccupancyAny, kThreadsPerBlock, 0));
    highOccupancyBlocks = std::max(1, sms * perSm);
    return {};
  }

  /// Queues one launch on the default stream.
  Status launch(TraceQuery query, TraceScheduling scheduling) {
    const int count = int(rays.size());
    if (count == 0) return {};
    if (scheduling == TraceScheduling::OneRayPerThread) {
      const int blocks = (count + kThreadsPerBlock - 1) / kThreadsPerBlock;
      if (query == TraceQuery::Closest) {
        traceKernel<false><<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count, hits.data(), nullptr);
        CUDA_CHECK_LAUNCH(traceKernel<false>);
      } else {
        traceKernel<true><<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count, nullptr, occluded.data());
        CUDA_CHECK_LAUNCH(traceKernel<true>);
      }
      return {};
    }
    CUDA_CHECK(cudaMemsetAsync(counter.data(), 0, sizeof(int)));
    const int blocks = std::min(persistentBlocks, (count + kThreadsPerBlock - 1) / kThreadsPerBlock);
    if (scheduling == TraceScheduling::PersistentHighOccupancy) {
      const int capped = std::min(highOccupancyBlocks, (count + kThreadsPerBlock - 1) / kThreadsPerBlock);
      if (query == TraceQuery::Closest) {
        kHighOccupancyClosest<<<capped, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count,
                                                            hits.data(), nullptr, counter.data());
        CUDA_CHECK_LAUNCH(kHighOccupancyClosest);
      } else {
        kHighOccupancyAny<<<capped, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count, nullptr,
                                                        occluded.data(), counter.data());
        CUDA_CHECK_LAUNCH(kHighOccupancyAny);
      }
      return {};
    }
    if (query == TraceQuery::Closest && scheduling == TraceScheduling::PersistentWithContraction) {
      return launchContractedPersistentClosest(nodes.data(), triangles.data(), rays.data(), count, hits.data(),
                                               counter.data(), blocks);
    } else if (query == TraceQuery::Closest) {
      persistentTraceKernel<false><<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count,
                                                                 hits.data(), nullptr, counter.data());
      CUDA_CHECK_LAUNCH(persistentTraceKernel<false>);
    } else if (scheduling == TraceScheduling::PersistentWithContraction) {
      return launchContractedPersistentAny(nodes.data(), triangles.data(), rays.data(), count, occluded.data(),
                                           counter.data(), blocks);
    } else if (scheduling == TraceScheduling::PersistentWithoutSpeculation) {
      persistentTraceKernel<true, false><<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(),
                                                                       count, nullptr, occluded.data(), counter.data());
      CUDA_CHECK_LAUNCH((persistentTraceKernel<true, false>));
    } else {
      persistentTraceKernel<true><<<blocks, kThreadsPerBlock>>>(nodes.data(), triangles.data(), rays.data(), count,
                                                                nullptr, occluded.data(), counter.data());
      CUDA_CHECK_LAUNCH(persistentTraceKernel<true>);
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

Result<std::vector<GpuHit>> traceClosest(const GpuBvh& bvh, const std::vector<Ray>& rays, TraceScheduling scheduling) {
  if (rays.empty()) return std::vector<GpuHit>{};
  if (Status s = checkInputs(rays); !s) return Error{s.message()};
  DeviceBatch batch;
  if (Status s = batch.prepare(bvh, rays, TraceQuery::Closest); !s) return Error{s.message()};
  if (Status s = poison(batch.hits); !s) return Error{s.message()};
  if (Status s = batch.launch(TraceQuery::Closest, scheduling); !s) return Error{s.message()};
  std::vector<GpuHit> hits;
  if (Status s = batch.hits.download(hits); !s) return Error{s.message()};
  return hits;
}

Result<std::vector<std::uint8_t>> traceAny(const GpuBvh& bvh, const std::vector<Ray>& rays, TraceScheduling scheduling) {
  if (rays.empty()) return std::vector<std::uint8_t>{};
  if (Status s = checkInputs(rays); !s) return Error{s.message()};
  DeviceBatch batch;
  if (Status s = batch.prepare(bvh, rays, TraceQuery::Any); !s) return Error{s.message()};
  if (Status s = poison(batch.occluded); !s) return Error{s.message()};
  if (Status s = batch.launch(TraceQuery::Any, scheduling); !s) return Error{s.message()};
  std::vector<std::uint8_t> occluded;
  if (Status s = batch.occluded.download(occluded); !s) return Error{s.message()};
  return occluded;
}

Result<TraceTiming> timeTrace(const GpuBvh& bvh, const std::vector<Ray>& rays, TraceQuery query,
                              const TraceBenchOptions& options) {
  if (rays.empty()) return Error{"timeTrace: no rays"};
  if (Status s = checkInputs(rays); !s) return Error{s.message()};
  DeviceBatch batch;
  if (Status s = batch.prepare(bvh, rays, query); !s) return Error{s.message()};
  for (int i = 0; i < options.warmup; ++i)
    if (Status s = batch.launch(query, options.scheduling); !s) return Error{s.message()};
  cudaEvent_t start = nullptr, stop = nullptr;
  if (cudaEventCreate(&start) != cudaSuccess || cudaEventCreate(&stop) != cudaSuccess)
    return Error{"timeTrace: cudaEventCreate failed"};
  std::vector<float> ms;
  Status failure;
  for (int i = 0; i < std::max(1, options.repeats) && failure; ++i) {
    cudaEventRecord(start);
    failure = batch.launch(query, options.scheduling);
    cudaEventRecord(stop);
    float elapsed = 0.0f;
    if (cudaEventSynchronize(stop) != cudaSuccess || cudaEventElapsedTime(&elapsed, start, stop) != cudaSuccess)
      failure = Error{"timeTrace: event timing failed"};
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

struct OcclusionTracer::Impl {
  int device = 0;
  DeviceBuffer<GpuBvhNode> nodes;
  DeviceBuffer<GpuTriangle> triangles;
  DeviceBuffer<Ray> rays;
  DeviceBuffer<std::uint8_t> occluded;
  DeviceBuffer<int> counter;
  cudaEvent_t start = nullptr, stop = nullptr;
  int persistentBlocks = 1;
  double kernelSeconds = 0.0;
  std::uint64_t raysTraced = 0;

  ~Impl() {
    CUDA_CHECK_LOG(cudaSetDevice(device));  // the buffers, freed after this body, live there
    if (start) CUDA_CHECK_LOG(cudaEventDestroy(start));
    if (stop) CUDA_CHECK_LOG(cudaEventDestroy(stop));
  }
};

OcclusionTracer::OcclusionTracer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OcclusionTracer::~OcclusionTracer() = default;
int OcclusionTracer::device() const { return impl_->device; }
double OcclusionTracer::kernelSeconds() const { return impl_->kernelSeconds; }
std::uint64_t OcclusionTracer::raysTraced() const { return impl_->raysTraced; }

Result<std::unique_ptr<OcclusionTracer>> OcclusionTracer::create(const GpuBvh& bvh, int device) {
  if (device < 0 || device >= deviceCount()) return Error{deviceDescription(device)};
  auto impl = std::make_unique<Impl>();
  impl->device = device;
  CUDA_CHECK(cudaSetDevice(device));
  if (Status s = impl->nodes.upload(bvh.nodes); !s) return Error{s.message()};
  if (Status s = impl->triangles.upload(bvh.triangles); !s) return Error{s.message()};
  if (Status s = impl->counter.allocate(1); !s) return Error{s.message()};
  CUDA_CHECK(cudaEventCreate(&impl->start));
  CUDA_CHECK(cudaEventCreate(&impl->stop));
  int sms = 0, perSm = 0;
  CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
  CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, persistentTraceKernel<true>, kThreadsPerBlock, 0));
  impl->persistentBlocks = std::max(1, sms * perSm);
  return std::unique_ptr<OcclusionTracer>(new OcclusionTracer(std::move(impl)));
}

Status OcclusionTracer::traceAny(std::span<const Ray> batch, std::vector<std::uint8_t>& answer) {
  answer.resize(batch.size());
  if (batch.empty()) return {};
  if (batch.size() > std::size_t(std::numeric_limits<int>::max() - 2 * kWarpSize))
    return Error{"OcclusionTracer: at most 2^31 - 65 rays in one batch"};
  Impl& m = *impl_;
  CUDA_CHECK(cudaSetDevice(m.device));
  if (m.rays.size() < batch.size()) {
    if (Status s = m.rays.allocate(batch.size()); !s) return s;
    if (Status s = m.occluded.allocate(batch.size()); !s) return s;
  }
  CUDA_CHECK(cudaMemcpy(m.rays.data(), batch.data(), batch.size() * sizeof(Ray), cudaMemcpyHostToDevice));
  CUDA_CHECK(cudaMemsetAsync(m.counter.data(), 0, sizeof(int)));
  const int count = int(batch.size());
  const int blocks = std::min(m.persistentBlocks, (count + kThreadsPerBlock - 1) / kThreadsPerBlock);
  CUDA_CHECK(cudaEventRecord(m.start));
  persistentTraceKernel<true><<<blocks, kThreadsPerBlock>>>(m.nodes.data(), m.triangles.data(), m.rays.data(), count,
                                                            nullptr, m.occluded.data(), m.counter.data());
  CUDA_CHECK_LAUNCH(persistentTraceKernel<true>);
  CUDA_CHECK(cudaEventRecord(m.stop));
  CUDA_CHECK(cudaMemcpy(answer.data(), m.occluded.data(), batch.size(), cudaMemcpyDeviceToHost));
  float ms = 0.0f;
  CUDA_CHECK(cudaEventElapsedTime(&ms, m.start, m.stop));
  m.kernelSeconds += double(ms) * 1e-3;
  m.raysTraced += batch.size();
  return {};
}

}  // namespace penumbra::cuda
