#pragma once
// The persistent 2-wide traversal kernels compiled with FMA contraction
// (traverse_contracted.cu), for TraceScheduling::PersistentWithContraction.
// Internal to cuda/: traverse.cu calls it. The filtered watertight test's
// edge functions use explicit unfused products and its rounding bound holds
// for fused operations too, so contraction moves t by an ulp and may reorder
// children on near-equal entry distances, but never changes a sign decision:
// answers differ from the host's only by ties at one distance.
#include <cstdint>

#include "cuda/bvh_build.h"
#include "cuda/bvh_traverse.h"
#include "cuda/traverse.h"
#include "engine/ray.h"
#include "engine/status.h"

namespace penumbra::cuda {

/// Queues one launch of `blocks` persistent blocks: closest hits into `hits`, or occlusion into `occluded`.
Status launchContractedPersistent(TraceQuery query, const GpuBvhNode* nodes, const GpuTriangle* triangles,
                                  const Ray* rays, int count, GpuHit* hits, std::uint8_t* occluded, int* counter,
                                  int blocks);

}  // namespace penumbra::cuda
