// The persistent traversal kernels again, built with nvcc's default FMA
// contraction (cuda/CMakeLists.txt builds traverse.cu without it, so that the
// kernels round as the host does): what contraction is worth, measured by
// gpu_validate.
#include "cuda/traverse_contracted.h"

#include "cuda/check.h"
#include "cuda/trace_kernels.cuh"

namespace penumbra::cuda {

Status launchContractedPersistentClosest(const GpuBvhNode* nodes, const GpuTriangle* triangles, const Ray* rays,
                                         int count, GpuHit* hits, int* counter, int blocks) {
  kernels::persistentTraceKernel<false>
      <<<blocks, kernels::kThreadsPerBlock>>>(nodes, triangles, rays, count, hits, nullptr, counter);
  CUDA_CHECK_LAUNCH(persistentTraceKernel<false> (contracted));
  return {};
}

Status launchContractedPersistentAny(const GpuBvhNode* nodes, const GpuTriangle* triangles, const Ray* rays,
                                     int count, std::uint8_t* occluded, int* counter, int blocks) {
  kernels::persistentTraceKernel<true>
      <<<blocks, kernels::kThreadsPerBlock>>>(nodes, triangles, rays, count, nullptr, occluded, counter);
  CUDA_CHECK_LAUNCH(persistentTraceKernel<true> (contracted));
  return {};
}

}  // namespace penumbra::cuda
