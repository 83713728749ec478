#pragma once
// Launches of the persistent traversal kernels compiled with FMA contraction
// (traverse_contracted.cu), for TraceScheduling::PersistentWithContraction.
// Internal to cuda/: traverse.cu calls them. The filtered watertight test's
// edge functions use explicit unfused products and its rounding bound holds
// for fused operations too, so contraction moves t by an ulp and may reorder
// children on near-equal entry distances, but never changes a sign decision:
// answers differ from the host's only by ties at one distance.
#include "cuda/bvh_build.h"
#include "cuda/bvh_traverse.h"
#include "engine/ray.h"
#include "engine/status.h"

namespace penumbra::cuda {

Status launchContractedPersistentClosest(const GpuBvhNode* nodes, const GpuTriangle* triangles, const Ray* rays,
                                         int count, GpuHit* hits, int* counter, int blocks);
Status launchContractedPersistentAny(const GpuBvhNode* nodes, const GpuTriangle* triangles, const Ray* rays,
                                     int count, std::uint8_t* occluded, int* counter, int blocks);

}  // namespace penumbra::cuda
