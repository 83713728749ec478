#pragma once
// The traversal kernels' thread scheduling, for traverse.cu, which launches
// them; cuda/bvh_traverse.h does the work per ray. Device code: include from
// .cu files only. Internal linkage, so that the kernels are the including
// file's own, compiled with its flags (--fmad=false, cuda/CMakeLists.txt).
#include <cstdint>

#include "cuda/bvh_traverse.h"

namespace penumbra::cuda::kernels {
namespace {

constexpr int kThreadsPerBlock = 128;
constexpr int kWarpSize = 32;

/// Ray is 32 bytes at a 32-byte stride from a cudaMalloc base: two 16-byte loads.
__device__ inline Ray loadRay(const Ray* rays, int i) {
  const float4* p = reinterpret_cast<const float4*>(rays + i);
  const float4 a = __ldg(p), b = __ldg(p + 1);
  Ray r;
  r.origin = Vec3(a.x, a.y, a.z);
  r.tMin = a.w;
  r.direction = Vec3(b.x, b.y, b.z);
  r.tMax = b.w;
  return r;
}

template <bool AnyHit, bool Speculative = false>
__device__ inline void traceOne(const GpuBvhNode* nodes, const GpuTriangle* triangles, const Ray* rays,
                                int i, GpuHit* hits, std::uint8_t* occluded) {
  GpuHit hit;
  const bool found = traverseBvh<AnyHit, false, Speculative>(nodes, triangles, loadRay(rays, i), hit);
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
__global__ void __launch_bounds__(kThreadsPerBlock) traceKernel(const GpuBvhNode* nodes,
                                                               const GpuTriangle* triangles, const Ray* rays,
                                                               int count, GpuHit* hits, std::uint8_t* occluded) {
  const int i = int(blockIdx.x * blockDim.x + threadIdx.x);
  if (i < count) traceOne<AnyHit>(nodes, triangles, rays, i, hits, occluded);
}

/// ptxas caps the registers so that MinBlocksPerSm blocks fit on one
/// multiprocessor. 8 (the default): at most 64 registers, 50% occupancy, which
/// the kernels reach without spills (uncapped, ptxas spends more on the
/// closest-hit kernel for nothing). 10: at most 48 registers, 62.5% occupancy,
/// more warps to hide the dependent node loads' latency, paid for in spills
/// (TraceScheduling::PersistentHighOccupancy; measured slower on Hopper, bench/gpu.md).
inline constexpr int kDefaultBlocksPerSm = 8;

template <bool AnyHit, bool Speculative = false, int MinBlocksPerSm = kDefaultBlocksPerSm>
__global__ void __launch_bounds__(kThreadsPerBlock, MinBlocksPerSm) persistentTraceKernel(
    const GpuBvhNode* nodes, const GpuTriangle* triangles, const Ray* rays, int count, GpuHit* hits,
    std::uint8_t* occluded, int* nextRay) {
  const int lane = int(threadIdx.x) & (kWarpSize - 1);
  for (;;) {
    int base = 0;
    if (lane == 0) base = atomicAdd(nextRay, kWarpSize);
    base = __shfl_sync(0xFFFFFFFFu, base, 0);
    if (base >= count) return;
    const int i = base + lane;
    if (i < count) traceOne<AnyHit, Speculative>(nodes, triangles, rays, i, hits, occluded);
  }
}

}  // namespace
}  // namespace penumbra::cuda::kernels
