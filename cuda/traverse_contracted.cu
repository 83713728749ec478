// The persistent 2-wide traversal kernels again, built with nvcc's default
// FMA contraction (cuda/CMakeLists.txt builds traverse.cu without it, so that
// the kernels round as the host does): what contraction is worth, measured by
// gpu_validate.
#include "cuda/traverse_contracted.h"

#include "cuda/check.h"
#include "cuda/trace_kernels.cuh"

namespace penumbra::cuda {

Status launchContractedPersistent(TraceQuery query, const GpuBvhNode* nodes, const GpuTriangle* triangles,
                                  const Ray* rays, int count, GpuHit* hits, std::uint8_t* occluded, int* counter,
                                  int blocks) {
  using kernels::BinaryLayout;
  if (query == TraceQuery::Closest)
    kernels::persistentTraceKernel<BinaryLayout, false>
        <<<blocks, kernels::kThreadsPerBlock>>>(nodes, triangles, rays, count, hits, nullptr, counter);
  else
    kernels::persistentTraceKernel<BinaryLayout, true>
        <<<blocks, kernels::kThreadsPerBlock>>>(nodes, triangles, rays, count, nullptr, occluded, counter);
  CUDA_CHECK_LAUNCH(persistentTraceKernel (contracted));
  return {};
}

}  // namespace penumbra::cuda
