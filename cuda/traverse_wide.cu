// The wide-layout traversal kernels: cuda/bvh_wide_traverse.h does the work
// per ray, cuda/trace_batch.cuh schedules the rays and moves the data, the
// same code as for the 2-wide layout (traverse.cu).
#include "cuda/traverse_wide.h"

#include "cuda/trace_batch.cuh"

namespace penumbra::cuda {

namespace {

/// The 8-wide layout of cuda/bvh_wide.h, for the kernels of cuda/trace_kernels.cuh.
/// Its any-hit traversal does not speculate: Speculative is ignored.
struct WideLayout {
  using Node = GpuWideNode;
  template <bool AnyHit, bool Speculative>
  __device__ static bool traverse(const Node* nodes, const GpuTriangle* triangles, const Ray& ray, GpuHit& hit) {
    return traverseWideBvh<AnyHit>(nodes, triangles, ray, hit);
  }
};

}  // namespace

Result<std::vector<GpuHit>> traceClosestWide(const GpuWideBvh& bvh, const std::vector<Ray>& rays,
                                             TraceScheduling scheduling) {
  return kernels::traceWith<WideLayout, false>(bvh, rays, scheduling);
}

Result<std::vector<std::uint8_t>> traceAnyWide(const GpuWideBvh& bvh, const std::vector<Ray>& rays,
                                               TraceScheduling scheduling) {
  return kernels::traceWith<WideLayout, true>(bvh, rays, scheduling);
}

Result<TraceTiming> timeTraceWide(const GpuWideBvh& bvh, const std::vector<Ray>& rays, TraceQuery query,
                                  const TraceBenchOptions& options) {
  return kernels::timeTraceWith<WideLayout>(bvh, rays, query, options);
}

}  // namespace penumbra::cuda
