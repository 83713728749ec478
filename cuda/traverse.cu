// The traversal kernels: cuda/bvh_traverse.h does the work per ray; this file
// only schedules rays onto threads and moves data.
#include "cuda/traverse.h"

#include <algorithm>
#include <limits>

#include "cuda/check.h"
#include "cuda/device.h"
#include "cuda/device_buffer.h"
#include "cuda/trace_batch.cuh"

namespace penumbra::cuda {

namespace {

using kernels::kThreadsPerBlock;
using kernels::kWarpSize;
using kernels::persistentTraceKernel;

}  // namespace

Result<std::vector<GpuHit>> traceClosest(const GpuBvh& bvh, const std::vector<Ray>& rays, TraceScheduling scheduling) {
  return kernels::traceWith<false>(bvh, rays, scheduling);
}

Result<std::vector<std::uint8_t>> traceAny(const GpuBvh& bvh, const std::vector<Ray>& rays, TraceScheduling scheduling) {
  return kernels::traceWith<true>(bvh, rays, scheduling);
}

Result<TraceTiming> timeTrace(const GpuBvh& bvh, const std::vector<Ray>& rays, TraceQuery query,
                              const TraceBenchOptions& options) {
  return kernels::timeTraceWith(bvh, rays, query, options);
}

struct OcclusionTracer::Impl {
  int device = 0;
  DeviceBuffer<GpuBvhNode> nodes;
  DeviceBuffer<GpuTriangle> triangles;
  DeviceBuffer<Ray> rays;
  DeviceBuffer<std::uint8_t> occluded;
  DeviceBuffer<int> counter;
  DeviceEvent start, stop;
  int persistentBlocks = 1;
  double kernelSeconds = 0.0;
  std::uint64_t raysTraced = 0;

  ~Impl() {
    CUDA_CHECK_LOG(cudaSetDevice(device));  // the buffers and events, released after this body, live there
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
  if (Status s = impl->nodes.upload(bvh.nodes); !s) return s.error();
  if (Status s = impl->triangles.upload(bvh.triangles); !s) return s.error();
  if (Status s = impl->counter.allocate(1); !s) return s.error();
  if (Status s = impl->start.create(); !s) return s.error();
  if (Status s = impl->stop.create(); !s) return s.error();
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
  CUDA_CHECK(cudaEventRecord(m.start.get()));
  persistentTraceKernel<true><<<blocks, kThreadsPerBlock>>>(m.nodes.data(), m.triangles.data(), m.rays.data(), count,
                                                            nullptr, m.occluded.data(), m.counter.data());
  CUDA_CHECK_LAUNCH((persistentTraceKernel<true>));
  CUDA_CHECK(cudaEventRecord(m.stop.get()));
  CUDA_CHECK(cudaMemcpy(answer.data(), m.occluded.data(), batch.size(), cudaMemcpyDeviceToHost));
  float ms = 0.0f;
  CUDA_CHECK(cudaEventElapsedTime(&ms, m.start.get(), m.stop.get()));
  m.kernelSeconds += double(ms) * 1e-3;
  m.raysTraced += batch.size();
  return {};
}

}  // namespace penumbra::cuda
